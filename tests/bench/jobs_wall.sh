#!/usr/bin/env bash
# Welding-job benchmark (issue 7): the sample T-joint job of deploy/run-sample-job.sh on the five
# services of a build (deploy/launch.sh, loopback). (1) Wall time from POST /v1/jobs to the
# verdict, one job at a time, each on a freshly simulated scan (another noise seed, so no scan
# surface is reused from the cache), median of N, with the per-step split of the median job.
# (2) Throughput: K jobs submitted at once (K new scans), jobs per minute until the last finishes.
#   tests/bench/jobs_wall.sh [BUILD_DIR] [N] [K]
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
# shellcheck source=deploy/lib/common.sh
. "$repo/deploy/lib/common.sh"  # call, upload, wait_job, load_env_file, machine_summary
build="$(cd "${1:-$repo/build}" && pwd)"
n=${2:-7}
k=${3:-8}
command -v jq >/dev/null || { echo "jq missing: run deploy/install-deps.sh" >&2; exit 1; }
run_dir="$(mktemp -d)"
cleanup() { "$repo/deploy/launch.sh" stop --run-dir "$run_dir" >/dev/null 2>&1 || true; rm -rf "$run_dir"; }
trap cleanup EXIT
env_file="$("$repo/deploy/launch.sh" start --build-dir "$build" --run-dir "$run_dir" --base-port 0 2>/dev/null)"
load_env_file "$env_file"
orch="$SEAMPATH_ORCHESTRATOR_URL"
lib="$repo/deploy/lib"  # the sample job's request builders
now_ms() { date +%s%3N; }

"$build/tools/workpiece/seampath-workpiece" tjoint "$run_dir/tjoint.ply"
"$build/tools/workpiece/seampath-workpiece" cell "$run_dir/cell.json"
cell="$(cat "$run_dir/cell.json")"
cad="$(upload "$run_dir/tjoint.ply" application/x-ply)"
request_for() {  # request_for SEED: a job request on a new simulated scan
  local image
  image="$(call POST "$SEAMPATH_SCAN_URL/v1/scans/simulate" \
    "$(jq -c --arg mesh "$cad" --argjson seed "$1" -f "$lib/tjoint-simulate.jq" <<<"$cell")" | jq -r .image)"
  jq -c --arg cad "$cad" --arg image "$image" --arg mode cad -f "$lib/tjoint-job.jq" <<<"$cell"
}
wait_done() { wait_job "$1" 600 0.01; }  # polls every 10 ms until a terminal state; prints the job
steps_of() { jq -r -f "$lib/step-times.jq"; }

echo "machine: $(machine_summary), load $(cut -d' ' -f1 /proc/loadavg)"
# The first job loads the CAD mesh into the cad service's cache; it is reported apart.
declare -a walls=() splits=()
for i in $(seq 0 "$n"); do
  request="$(request_for $((100 + i)))"
  t0=$(now_ms)
  id="$(call POST "$orch/v1/jobs" "$request" | jq -r .id)"
  job="$(wait_done "$id")"
  wall=$(($(now_ms) - t0))
  [[ "$(jq -r .result.verdict <<<"$job")" == proceed ]] || { echo "job $id: $(jq -c '{state, error}' <<<"$job")" >&2; exit 1; }
  if ((i == 0)); then
    echo "first job (CAD not cached yet): $wall ms: $(steps_of <<<"$job")"
  else
    walls+=("$wall")
    splits+=("$(steps_of <<<"$job")")
  fi
done
median_index=$(printf '%s\n' "${walls[@]}" | cat -n | sort -k2 -n | awk -v m=$(((n + 1) / 2)) 'NR == m {print $1 - 1}')
echo "submission → verdict, one job at a time, median of $n: ${walls[$median_index]} ms (all: ${walls[*]} ms)"
echo "  steps of the median job: ${splits[$median_index]}"

declare -a requests=() ids=()
for i in $(seq 1 "$k"); do requests+=("$(request_for $((1000 + i)))"); done
t0=$(now_ms)
for r in "${requests[@]}"; do ids+=("$(call POST "$orch/v1/jobs" "$r" | jq -r .id)"); done
for id in "${ids[@]}"; do wait_done "$id" >/dev/null; done
total=$(($(now_ms) - t0))
echo "$k jobs submitted at once: all done in $total ms: $(awk -v k="$k" -v t="$total" 'BEGIN {printf "%.0f", k * 60000 / t}') jobs/minute"
