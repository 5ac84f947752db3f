#!/usr/bin/env bash
# End-to-end tests of what the view sweep (tests/sweep) does in the core, done through the job
# API (POST /v1/jobs) on the five real services (deploy/launch.sh, ephemeral loopback ports):
# the sample cell of tools/workpiece, the T-joint off its nominal pose, stripe images simulated
# by the scan service at the part's true pose.
#   tests/e2e/job_views_test.sh BUILD_DIR
#   1. Online mode (no CAD) with the rays aimed at the true seam points: the path step picks on
#      the scan's points (surface "points") and every p2 lies within 0.2 mm of its seam point.
#   2. Two scans: the turned pose's (scan_0: 15° about the seam, lower over the web; see
#      tests/e2e/turn-pose.jq) and the cell's own. The job decodes both and merges them; its
#      visible step sees the CAD from both scanners: its cloud is the one the cell's pose gives
#      alone (that view sees all the turned one does, and more), not the turned pose's own; it
#      proceeds, and every control point is as close to the true seam as in the one-scan job
#      from the cell's pose, within 0.05 mm. (A turn about the seam's normal, the view's own
#      axis, sees just what the cell's pose sees, so it could not show the union.)
# Exit 0 pass, 1 fail; the services are stopped and the temporary directory removed.
set -euo pipefail

build_dir="$(cd "${1:?usage: job_views_test.sh BUILD_DIR}" && pwd)"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
# shellcheck source=deploy/lib/common.sh
. "$repo/deploy/lib/common.sh"  # pass, fail, fatal, call, upload, wait_job, ...
launch="$repo/deploy/launch.sh"
lib="$repo/deploy/lib"  # the sample job's request builders
work="$(mktemp -d "${TMPDIR:-/tmp}/seampath-job-views-test.XXXXXX")"
run_dir="$work/run"
started=0

cleanup() {
  local rc=$1 name
  trap - EXIT INT TERM
  if ((started)); then "$launch" stop --run-dir "$run_dir" >/dev/null 2>&1 || true; fi
  if ((rc != 0)); then
    for name in orchestrator cad registration; do log_tail "$run_dir/$name.log" 15; done
  fi
  rm -rf "$work"
  exit "$rc"
}
trap_cleanup

unset_seampath_env
require_tools curl jq
workpiece="$(workpiece_tool "$build_dir")"

start_services "$build_dir" "$run_dir" "$work/launch.err"
started=1
orch=$SEAMPATH_ORCHESTRATOR_URL
auth=()  # open API

submit() { call POST "$orch/v1/jobs" "$1" | jq -r .id; }
run_job() { wait_job "$(submit "$1")"; }
# errors JOB: each translated control point's distance (mm) from its true seam point.
errors() { jq -c --argjson truth "$truth" -f "$lib/seam-errors.jq" <<<"$1" 2>/dev/null || echo '[]'; }
rounded() { jq -c 'map(. * 1000 | round / 1000)' <<<"$1"; }
# image CELL_JSON SEED: the stripe image of the real part where it truly lies, seen from the
# cell's robot pose (the scan service's simulator).
image() {
  call POST "$SEAMPATH_SCAN_URL/v1/scans/simulate" \
    "$(jq -c --arg mesh "$cad_id" --argjson seed "$2" -f "$lib/tjoint-simulate.jq" "$1")" | jq -r .image
}
summary() { jq -c '{state, error, result: (.result // {} | {verdict, global_rmse_mm, local_rmse_mm, reasons})}' <<<"$1"; }

"$workpiece" tjoint "$work/tjoint.ply"
"$workpiece" cell "$work/cell.json"
jq --argjson deg -15 -f "$repo/tests/e2e/turn-pose.jq" "$work/cell.json" >"$work/cell-turned.json"
cad_id="$(upload "$work/tjoint.ply" application/x-ply)"  # the real part is the nominal one, placed off
truth="$(jq -c .true_seam_points "$work/cell.json")"
image_a="$(image "$work/cell.json" 7)"
image_b="$(image "$work/cell-turned.json" 8)"
one_scan="$(jq -c --arg cad "$cad_id" --arg image "$image_a" --arg mode cad -f "$lib/tjoint-job.jq" "$work/cell.json")"

# 1. Online mode, the rays aimed at the true seam points along the cell's pick direction.
online="$(jq -c --arg cad "" --arg image "$image_a" --arg mode online -f "$lib/tjoint-job.jq" "$work/cell.json" |
  jq -c --argjson truth "$truth" '.path.rays |= [to_entries[] | .value.direction as $d | $truth[.key] as $p |
    {origin: [range(3) as $i | $p[$i] - 80 * $d[$i]], direction: $d}]')"
job="$(run_job "$online")"
e_online="$(errors "$job")"
if jq -e '.state == "succeeded" and .result.mode == "online" and
    (.steps[] | select(.name == "path") | .state) == "succeeded"' <<<"$job" >/dev/null &&
  jq -e 'length == 3 and all(. <= 0.2)' <<<"$e_online" >/dev/null; then
  pass "online job picks on the scan's points: p2 $(rounded "$e_online") mm from the true seam points (≤ 0.2)"
else
  fail "online job: errors $e_online mm, $(jq -c '{state, error, steps: [.steps[] | {name, state, error}]}' <<<"$job")"
fi

# 2. One scan from each pose, then both in one job (the turned pose first). The jobs set an
# incidence limit (the route's default has none), so that the turned pose sees less of the part
# than the cell's and the union's cloud tells the two apart.
one_scan="$(jq -c '.visible.max_incidence_deg = 75' <<<"$one_scan")"
scan_b="$(jq -c --arg image "$image_b" '{image: $image, calibration, robot_pose, hand_eye}' "$work/cell-turned.json")"
job_a="$(run_job "$one_scan")"
job_b="$(run_job "$(jq -c --argjson b "$scan_b" '.scans = [$b]' <<<"$one_scan")")"
job2="$(run_job "$(jq -c --argjson b "$scan_b" '.scans = [$b] + .scans' <<<"$one_scan")")"
e_a="$(errors "$job_a")"
e_b="$(errors "$job_b")"
e2="$(errors "$job2")"
if [[ $(jq -r .state <<<"$job_a") == succeeded ]] && jq -e 'length == 3' <<<"$e_a" >/dev/null; then
  pass "one-scan job from the cell's pose proceeds: global RMSE $(jq '.result.global_rmse_mm * 1000 | round / 1000' <<<"$job_a") mm, control points $(rounded "$e_a") mm from the true seam (from the turned pose alone: $(rounded "$e_b"))"
else
  fail "one-scan job: $(summary "$job_a")"
fi
if jq -e '.state == "succeeded" and ([.steps[].name] | index(["scan_0", "scan_1", "merge", "verify"]) != null) and
    all(.steps[]; .state == "succeeded")' <<<"$job2" >/dev/null &&
  jq -e --argjson one "$e_a" 'length == 3 and ([range(3) as $k | .[$k] <= $one[$k] + 0.05] | all)' <<<"$e2" >/dev/null; then
  pass "two-scan job proceeds: global RMSE $(jq '.result.global_rmse_mm * 1000 | round / 1000' <<<"$job2") mm, control points $(rounded "$e2") mm from the true seam (one scan: $(rounded "$e_a"), tolerance 0.05)"
else
  fail "two-scan job: errors $e2 mm (one scan: $e_a), $(summary "$job2"), steps $(jq -c '[.steps[] | {name, state}]' <<<"$job2")"
fi
visible_cloud() { jq -r '.steps[] | select(.name == "visible") | .artifacts.cloud // empty' <<<"$1"; }
v_a="$(visible_cloud "$job_a")"
v_b="$(visible_cloud "$job_b")"
v2="$(visible_cloud "$job2")"
if [[ -n $v_a && $v2 == "$v_a" && $v_b != "$v_a" ]]; then
  pass "the two-scan job's visible CAD is the union of both scanners' views: the cloud of the cell's pose ($v_a), not the turned pose's own ($v_b)"
else
  fail "visible clouds: two scans $v2, the cell's pose alone $v_a, the turned pose alone $v_b"
fi

((failures == 0)) || fatal "$failures check(s) failed"
echo "job_views_test: all checks passed"
