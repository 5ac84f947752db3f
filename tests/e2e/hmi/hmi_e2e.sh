#!/usr/bin/env bash
# Browser end-to-end test of the web HMI (issue 8): the five services on ephemeral loopback
# ports (deploy/launch.sh), Debian's headless Chromium driven by playwright-core.
#   tests/e2e/hmi/hmi_e2e.sh BUILD_DIR OUT_DIR PART
# PART: picking (load the sample T-joint, click three points on its seam, check markers and
# frames) or job (also attach the sample scan, run the job, check verdict, RMSE and the RAPID
# program; a deformed part is flagged). Screenshots go to OUT_DIR. Exit 0 pass, 1 fail,
# 77 skipped (no chromium, node, HMI bundle or playwright-core; for `job`: no jobs API or no
# demo cell in seampath-workpiece yet).
set -euo pipefail

build_dir="$(cd "${1:?usage: hmi_e2e.sh BUILD_DIR OUT_DIR PART}" && pwd)"
out_dir="${2:?}"
part="${3:?}"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
# shellcheck source=deploy/lib/common.sh
. "$repo/deploy/lib/common.sh"  # trap_cleanup, unset_seampath_env, load_env_file, log_tail
skip() { echo "SKIP: $*"; exit 77; }

chromium="${SEAMPATH_CHROMIUM:-/usr/bin/chromium}"
[[ -x $chromium ]] || skip "no $chromium (deploy/install-deps.sh installs Debian's chromium)"
command -v node >/dev/null || skip "no node (deploy/install-deps.sh installs it)"
[[ -f $build_dir/services/hmi/dist/index.html ]] || skip "no HMI bundle in $build_dir (configured without node/npm?)"
node_modules="$build_dir/services/hmi/node_modules"
[[ -d $node_modules/playwright-core ]] || skip "no playwright-core in $node_modules"
for name in orchestrator cad scan registration export; do
  [[ -x $build_dir/services/$name/seampath-$name ]] || { echo "FAIL: missing seampath-$name (build all first)"; exit 1; }
done

# Hermetic: no SEAMPATH_* setting of the caller (tokens, a directory, ports) reaches the services.
unset_seampath_env

work="$(mktemp -d "${TMPDIR:-/tmp}/seampath-hmi-e2e.XXXXXX")"
run_dir="$work/run"
started=0
cleanup() {
  local rc=$1 f
  trap - EXIT INT TERM
  if ((started)); then "$repo/deploy/launch.sh" stop --run-dir "$run_dir" >/dev/null 2>&1 || true; fi
  if ((rc != 0 && rc != 77)) && [[ -d $run_dir ]]; then
    for f in "$run_dir"/*.log; do log_tail "$f" 8 "$(basename "$f")"; done
  fi
  rm -rf "$work"
  exit "$rc"
}
trap_cleanup

workpiece="$build_dir/tools/workpiece/seampath-workpiece"
"$workpiece" tjoint "$work/tjoint.ply"
cell=""
if [[ $part == job ]]; then
  # The demo cell (nominal and true pose, scanner, picks) and a deformed part for the flagged run.
  "$workpiece" cell "$work/cell.json" >/dev/null 2>&1 || skip "seampath-workpiece has no 'cell' command yet (issue 7)"
  cell="$work/cell.json"
  "$workpiece" tjoint --web-tilt-deg 3 "$work/tjoint-deformed.ply"
fi

# The job part runs with tokens (an operator and a viewer): sign-in, roles and Bearer headers.
auth=()
[[ $part == job ]] && auth=(--auth)
started=1
env_file="$("$repo/deploy/launch.sh" start --build-dir "$build_dir" --run-dir "$run_dir" --base-port 0 "${auth[@]}")" ||
  { started=0; echo "FAIL: launch.sh start failed"; exit 1; }
load_env_file "$env_file"

rm -rf "$out_dir" && mkdir -p "$out_dir"  # only this run's screenshots
HMI_NODE_MODULES="$node_modules" HMI_CHROMIUM="$chromium" HMI_OUT="$out_dir" HMI_WORK="$work" HMI_CELL="$cell" \
  node "$repo/tests/e2e/hmi/hmi_test.mjs" "$part"
