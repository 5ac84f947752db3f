#!/usr/bin/env bash
# End-to-end tests of the orchestrator's welding jobs (issue 7) on the five real services,
# started by deploy/launch.sh --auth on ephemeral loopback ports.
#   tests/e2e/jobs_test.sh BUILD_DIR
# The demo T-joint of tools/workpiece, placed off its nominal pose, its stripe image simulated
# by the scan service:
#   1. the job succeeds, every translated control point within 0.3 mm of the true seam point,
#      and the RAPID program's weld robtargets are those points;
#   2. the skewed part is flagged and exports nothing;
#   3. online mode (no CAD) produces a path on the scan;
#   4. the registration service killed before the job reaches verify, restarted while verify is
#      retried: the job finishes;
#   5. the orchestrator killed with SIGKILL mid-job and restarted: every job finishes, none lost;
#   6. 50 jobs submitted at once all finish;
#   7. an upload interrupted half-way leaves no artifact.
# Exit 0 pass, 1 fail; the services are stopped and the temporary directory removed.
set -euo pipefail

build_dir="$(cd "${1:?usage: jobs_test.sh BUILD_DIR}" && pwd)"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
# shellcheck source=deploy/lib/common.sh
. "$repo/deploy/lib/common.sh"  # pass, fail, fatal, call, upload, wait_job, ...
launch="$repo/deploy/launch.sh"
lib="$repo/deploy/lib"  # the sample job's request builders
work="$(mktemp -d "${TMPDIR:-/tmp}/seampath-jobs-test.XXXXXX")"
run_dir="$work/run"
started=0
declare -a extra_pids=()  # services restarted by this test (launch.sh does not know them)

cleanup() {
  local rc=$1 pid name
  trap - EXIT INT TERM
  for pid in "${extra_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${extra_pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if ((started)); then "$launch" stop --run-dir "$run_dir" >/dev/null 2>&1 || true; fi
  if ((rc != 0)); then
    for name in orchestrator registration; do
      for f in "$run_dir/$name.log" "$work/$name-restarted.log"; do log_tail "$f" 15; done
    done
  fi
  rm -rf "$work"
  exit "$rc"
}
trap_cleanup

# Hermetic: no SEAMPATH_* setting of the caller reaches the services.
unset_seampath_env
require_tools curl jq
workpiece="$(workpiece_tool "$build_dir")"

# Six attempts per step (7.75 s of backoff) leave the restart of test 4 time on a loaded machine;
# launch.sh passes SEAMPATH_* settings through, and only the orchestrator knows this one.
export SEAMPATH_STEP_ATTEMPTS=6
start_services "$build_dir" "$run_dir" "$work/launch.err" --auth
started=1
orch=$SEAMPATH_ORCHESTRATOR_URL
auth=(-H "Authorization: Bearer $SEAMPATH_TOKEN")

submit() { call POST "$orch/v1/jobs" "$1" | jq -r .id; }
# argv_of PID PORT: the process's command line into the array `argv`, with --port PORT (a
# service started on --port 0 must come back on the port the others know).
argv_of() {
  local i
  mapfile -d '' -t argv <"/proc/$1/cmdline"
  for ((i = 0; i + 1 < ${#argv[@]}; i++)); do
    if [[ ${argv[$i]} == --port ]]; then argv[$((i + 1))]=$2; fi
  done
}

"$workpiece" tjoint "$work/tjoint.ply"
"$workpiece" tjoint --web-skew-deg 2 "$work/tjoint-skewed.ply"
"$workpiece" cell "$work/cell.json"
"$workpiece" cell --deformed "$work/cell-deformed.json"
cad_id="$(upload "$work/tjoint.ply" application/x-ply)"

# job_request CELL_JSON REAL_PART_PLY [online]: simulates the scan of the real part where it
# really lies and prints the job request (nominal CAD, seam picks, the scan).
job_request() {
  local cell real_id image
  cell="$(cat "$1")"
  real_id="$(upload "$2" application/x-ply)"
  image="$(call POST "$SEAMPATH_SCAN_URL/v1/scans/simulate" \
    "$(jq -c --arg mesh "$real_id" --argjson seed 7 -f "$lib/tjoint-simulate.jq" <<<"$cell")" | jq -r .image)"
  jq -c --arg cad "$cad_id" --arg image "$image" --arg mode "${3:-cad}" -f "$lib/tjoint-job.jq" <<<"$cell"
}
truth="$(jq -c .true_seam_points "$work/cell.json")"
request="$(job_request "$work/cell.json" "$work/tjoint.ply")"

# 1. The T-joint job.
job="$(wait_job "$(submit "$request")")"
errors="$(jq -c --argjson truth "$truth" -f "$lib/seam-errors.jq" <<<"$job" 2>/dev/null)" || errors="[]"  # no result: fails below
if [[ $(jq -r .state <<<"$job") == succeeded ]] && jq -e 'length == 3 and all(. < 0.3)' <<<"$errors" >/dev/null; then
  pass "T-joint job succeeded: $(jq -c 'map(. * 1000 | round / 1000)' <<<"$errors") mm from the true seam points"
else
  fail "T-joint job: $(jq -c '{state, error, result: (.result | {verdict, global_rmse_mm, local_rmse_mm, reasons})}' <<<"$job")"
fi
rapid_id="$(jq -r '.result.programs.rapid // empty' <<<"$job")"
if [[ -n $rapid_id ]] && curl -fsS -m 30 "${auth[@]}" -o "$work/program.mod" "$orch/v1/artifacts/$rapid_id"; then
  # CONST robtarget pWeld1:=[[x,y,z],[q1,q2,q3,q4],…]: the weld targets in the base frame (default work object).
  robtargets="$(grep -oE 'pWeld[0-9]+ *:= *\[\[[^]]*\]' "$work/program.mod" | sed -E 's/.*\[\[([^]]*)\]/[\1]/' | jq -sc .)"
  if jq -e --argjson r "$robtargets" '[.result.control_points[].translated] as $t | ($r | length) == ($t | length) and
      ([range($t | length) as $k | range(3) as $i | ($r[$k][$i] - $t[$k][$i]) | fabs] | all(. < 1e-3))' <<<"$job" >/dev/null; then
    pass "RAPID weld robtargets are the translated control points: $robtargets"
  else
    fail "RAPID robtargets $robtargets differ from $(jq -c '[.result.control_points[].translated]' <<<"$job")"
  fi
else
  fail "no RAPID program to download"
fi

# 2. The skewed part is flagged and exports nothing.
job="$(wait_job "$(submit "$(job_request "$work/cell-deformed.json" "$work/tjoint-skewed.ply")")")"
if jq -e '.state == "flagged" and .result.verdict == "flagged" and (.result.programs | length) == 0 and
    (.steps[] | select(.name == "export") | .state) == "skipped" and (.result.reasons | length) > 0' <<<"$job" >/dev/null; then
  pass "skewed part flagged, nothing exported: $(jq -c '[.result.reasons[] | .message // .]' <<<"$job")"
else
  fail "skewed part: $(jq -c '{state, result}' <<<"$job")"
fi

# 3. Online mode: the picks land on the scanned mesh.
job="$(wait_job "$(submit "$(job_request "$work/cell.json" "$work/tjoint.ply" online)")")"
if jq -e '.state == "succeeded" and .result.mode == "online" and (.result.control_points | length) == 3 and
    (.result.programs.rapid | type) == "string"' <<<"$job" >/dev/null; then
  pass "online mode: a path on the scan, $(jq -c --argjson truth "$truth" '[.result.control_points | to_entries[] | .key as $k |
    .value.translated as $t | ([range(3) | ($t[.] - $truth[$k][.]) | . * .] | add | sqrt * 100 | round / 100)]' <<<"$job") mm from the true seam points"
else
  fail "online mode: $(jq -c '{state, error, steps: [.steps[] | {name, state}]}' <<<"$job")"
fi

# 4. The registration service killed (SIGKILL) before the job reaches verify, restarted on its
# port while verify is retried. (Killed once the job had started, the whole job could finish
# first on a fast machine: a verify step takes ~50 ms.)
reg_pid="$(cat "$run_dir/registration.pid")"
argv_of "$reg_pid" "${SEAMPATH_REGISTRATION_URL##*:}"
kill -KILL "$reg_pid"
while kill -0 "$reg_pid" 2>/dev/null; do sleep 0.01; done
id="$(submit "$request")"
for _ in $(seq 1 400); do  # until verify has failed once against the dead port
  [[ $(call GET "$orch/v1/jobs/$id" | jq -r '.steps[] | select(.name == "verify") | .attempt') -ge 2 ]] && break
  sleep 0.02
done
"${argv[@]}" </dev/null >"$work/registration-restarted.out" 2>"$work/registration-restarted.log" &
extra_pids+=($!)
job="$(wait_job "$id")"
if jq -e '.state == "succeeded" and ((.steps[] | select(.name == "verify") | .attempt) >= 2)' <<<"$job" >/dev/null; then
  pass "registration killed before verify and restarted: the job finished ($(jq -c '.steps[] | select(.name == "verify") | {attempt}' <<<"$job"))"
else
  fail "registration restart: $(jq -c '{state, error, verify: (.steps[] | select(.name == "verify"))}' <<<"$job")"
fi

# 5. The orchestrator killed with SIGKILL mid-job, restarted on its data: none lost.
ids=()
for _ in 1 2 3; do ids+=("$(submit "$request")"); done
for _ in $(seq 1 200); do [[ $(job_state "${ids[0]}") == running ]] && break; sleep 0.02; done
orch_pid="$(cat "$run_dir/orchestrator.pid")"
argv_of "$orch_pid" "${orch##*:}"
kill -KILL "$orch_pid"
sleep 0.2
"${argv[@]}" --job-workers 4 </dev/null >"$work/orchestrator-restarted.out" 2>"$work/orchestrator-restarted.log" &
extra_pids+=($!)
for _ in $(seq 1 100); do curl -fsS -m 2 "$orch/healthz" >/dev/null 2>&1 && break; sleep 0.1; done
finished=0
for id in "${ids[@]}"; do
  [[ $(wait_job "$id" | jq -r .state) == succeeded ]] && finished=$((finished + 1))
done
if ((finished == ${#ids[@]})); then
  pass "orchestrator SIGKILLed with ${#ids[@]} jobs in flight and restarted: all ${#ids[@]} succeeded"
else
  fail "after the orchestrator restart only $finished of ${#ids[@]} jobs succeeded"
fi

# 6. 50 jobs at once.
mkdir -p "$work/many"
curl_pids=()
for i in $(seq 1 50); do
  curl -sS -m 60 "${auth[@]}" -H 'Content-Type: application/json' --data-binary "$request" \
    -o "$work/many/$i.json" -w '%{http_code}' "$orch/v1/jobs" >"$work/many/$i.code" &
  curl_pids+=($!)
done
wait_all=0
for pid in "${curl_pids[@]}"; do wait "$pid" || wait_all=1; done
accepted=$(grep -lx 202 "$work"/many/*.code | wc -l)
t0=$SECONDS
done_count=0
for f in "$work"/many/*.json; do
  id="$(jq -r '.id // empty' "$f")"
  [[ -n $id ]] && [[ $(wait_job "$id" 300 | jq -r .state) == succeeded ]] && done_count=$((done_count + 1))
done
if ((accepted == 50 && done_count == 50 && wait_all == 0)); then
  pass "50 jobs submitted at once: all accepted and succeeded (the last within $((SECONDS - t0)) s)"
else
  fail "50 jobs: $accepted accepted, $done_count succeeded"
fi

# 7. An upload interrupted half-way leaves no artifact.
head -c 200000 /dev/urandom >"$work/whole.bin"
head -c 100000 "$work/whole.bin" >"$work/half.bin"
port="${orch##*:}"
{
  exec 3<>"/dev/tcp/127.0.0.1/$port"
  printf 'POST /v1/artifacts HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer %s\r\nContent-Type: application/octet-stream\r\nContent-Length: 200000\r\n\r\n' \
    "$SEAMPATH_TOKEN" >&3
  cat "$work/half.bin" >&3
  exec 3>&-
} || true
sleep 0.5
missing=0
for f in whole half; do
  code="$(curl -sS -m 10 "${auth[@]}" -o /dev/null -w '%{http_code}' -I "$orch/v1/artifacts/sha256:$(sha256sum "$work/$f.bin" | cut -d' ' -f1)")"
  [[ $code == 404 ]] && missing=$((missing + 1))
done
if ((missing == 2)); then pass "an upload cut off half-way left no artifact (neither the whole nor the half is stored)"
else fail "an interrupted upload left an artifact behind"; fi

((failures == 0)) || fatal "$failures check(s) failed"
echo "jobs_test: all checks passed"
