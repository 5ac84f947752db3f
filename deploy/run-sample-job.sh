#!/usr/bin/env bash
# The README's main command: installs the dependencies, builds the services, starts all five on
# loopback (deploy/launch.sh), checks their health, runs the sample job, and stops them again
# (also on failure or Ctrl-C). Exits non-zero on any failure, a non-graceful shutdown included.
#
#   deploy/run-sample-job.sh [--base-port N] [--build-dir DIR --no-build]
#     --base-port N   first port (default 8080; 0 = ephemeral ports)
#     --build-dir DIR use the binaries of another build (with --no-build: as they are)
#
# Build: Release, tests and benchmarks off, into build-release/ (kept apart from build/, which
# deploy/run-tests.sh configures with tests on, so neither invalidates the other).
#
# The sample job: after an artifact round trip of the tee CAD file of tests/data (upload, fetch back,
# sha256 check), the welding method end to end on a sample T-joint (tools/workpiece): the part
# is generated, placed in the cell off its nominal pose by a known transform, its stripe image is
# simulated by the scan service, and a job (POST /v1/jobs) with three picks along the seam runs
# through cad, scan, registration and export. It prints the verdict, the global and local RMSE,
# each control point's deviation and its distance from where the seam really is, and where the
# RAPID, KRL and XML programs were written (sample-job-output/, or $SEAMPATH_SAMPLE_OUT). A second
# job on a deformed part (the web skewed 2° on the flange) must come back flagged, with reasons
# and no programs.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
# shellcheck source=deploy/lib/common.sh
. "$repo/deploy/lib/common.sh"  # call, upload, wait_job, json_field, url_key, ...

base_port=8080
build_dir_arg=""
no_build=0
while (($#)); do
  case $1 in
    --base-port) base_port=${2:?--base-port needs a value}; shift 2 ;;
    --build-dir) build_dir_arg=${2:?--build-dir needs a value}; shift 2 ;;
    --no-build) no_build=1; shift ;;
    -h | --help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "run-sample-job.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

build_dir="${build_dir_arg:-$repo/build-release}"
data_dir="$repo/tests/data"
sample="$data_dir/weld_tee/8in10in_tee_01.ply"
sample_type="application/x-ply"  # PLY has no registered media type; the store keeps what we send

step() { printf '\n==> %s\n' "$*"; }
fail() { echo "run-sample-job.sh: FAILED: $*" >&2; exit 1; }
fatal() { fail "$@"; }  # how the helpers of common.sh (call, upload, wait_job) give up

run_dir=""
started=0
cleanup() {
  local rc=$1
  trap - EXIT INT TERM
  if ((started)); then
    step "stopping the services"
    if ! deploy/launch.sh stop --run-dir "$run_dir"; then
      echo "run-sample-job.sh: FAILED: not every service shut down cleanly (logs: $run_dir)" >&2
      ((rc != 0)) || rc=1
    fi
  fi
  if [[ -n $run_dir ]]; then
    if ((rc == 0)); then
      rm -rf "$run_dir"
    else
      echo "run-sample-job.sh: service logs kept in $run_dir" >&2
    fi
  fi
  echo
  if ((rc == 0)); then echo "run-sample-job.sh: OK"; else echo "run-sample-job.sh: FAILED (exit $rc)" >&2; fi
  exit "$rc"
}
trap_cleanup

if ((!no_build)); then
  step "installing dependencies (deploy/install-deps.sh)"
  deploy/install-deps.sh

  step "building (Release, into $(basename "$build_dir")/)"
  build_start=$SECONDS
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DSEAMPATH_BUILD_TESTS=OFF -DSEAMPATH_BUILD_BENCH=OFF
  cmake --build "$build_dir"
  echo "build: $((SECONDS - build_start)) s"
fi

[[ -f $sample ]] || fail "sample data not found: $sample (the real test data lives in tests/data)"

step "starting the services on 127.0.0.1 (deploy/launch.sh)"
run_dir="$(mktemp -d "${TMPDIR:-/tmp}/seampath-sample.XXXXXX")"
started=1  # from here on, an interruption stops whatever was started
# --auth: the orchestrator requires bearer tokens on /v1 (an operator and a viewer token are
# generated into the run dir), as a shop-floor deployment would.
if ! env_file="$(deploy/launch.sh start --build-dir "$build_dir" --run-dir "$run_dir" --base-port "$base_port" --auth)"; then
  started=0  # launch.sh has already stopped the services it started
  fail "the services did not start (error above)"
fi
load_env_file "$env_file"

step "health"
declare -A health=()
for name in orchestrator cad scan registration export; do
  key="$(url_key "$name")"
  url="${!key}"
  body="$(curl -fsS -m 5 "$url/healthz")" || fail "GET $url/healthz failed"
  [[ $body == *'"status":"ok"'* && $body == *"\"service\":\"$name\""* ]] ||
    fail "GET $url/healthz answered $body"
  health[$name]="$(printf '%-13s %-24s %s' "$name" "$url" "$body")"
done
echo "all ${#health[@]} services answer GET /healthz with status ok"

step "sample job: artifact round trip of $(basename "$sample")"
orch="$SEAMPATH_ORCHESTRATOR_URL"
# The operator token that launch.sh --auth generated; without it /v1 answers 401.
auth=(-H "Authorization: Bearer ${SEAMPATH_TOKEN:?launch.sh --auth wrote no token}")
code="$(curl -sS -m 10 -o /dev/null -w '%{http_code}' "$orch/v1/jobs")"
[[ $code == 401 ]] || fail "GET /v1/jobs without a token answered $code, expected 401"
echo "tokens:    /v1 without a token → 401; the operator token is used from here on"
size="$(wc -c <"$sample" | tr -d ' ')"
expected_id="sha256:$(sha256sum "$sample" | cut -d' ' -f1)"
response="$(curl -sS -m 30 "${auth[@]}" -X POST -H "Content-Type: $sample_type" --data-binary "@$sample" \
  -w '\n%{http_code}' "$orch/v1/artifacts")" || fail "POST $orch/v1/artifacts: curl failed"
code="${response##*$'\n'}"
body="${response%$'\n'*}"
[[ $code == 201 ]] || fail "POST /v1/artifacts answered $code, expected 201: $body"
id="$(json_field id "$body")"
echo "uploaded:  $body"
[[ $id == "$expected_id" ]] || fail "artifact id $id is not the sha256 of the file ($expected_id)"
[[ "$(json_field size "$body")" == "$size" ]] || fail "artifact size is not $size bytes: $body"
[[ "$(json_field media_type "$body")" == "$sample_type" ]] || fail "media type not kept: $body"

fetched="$run_dir/fetched.ply"
code="$(curl -sS -m 30 "${auth[@]}" -o "$fetched" -D "$run_dir/fetched.headers" -w '%{http_code}' "$orch/v1/artifacts/$id")" ||
  fail "GET $orch/v1/artifacts/$id: curl failed"
[[ $code == 200 ]] || fail "GET /v1/artifacts/$id answered $code: $(head -c 500 "$fetched")"
fetched_id="sha256:$(sha256sum "$fetched" | cut -d' ' -f1)"
echo "fetched:   $(wc -c <"$fetched" | tr -d ' ') bytes, $fetched_id"
[[ $fetched_id == "$id" ]] || fail "fetched bytes hash to $fetched_id, not $id"
cmp -s "$sample" "$fetched" || fail "fetched bytes differ from $sample"
content_type="$(sed -n -E 's/^[Cc]ontent-[Tt]ype:[[:space:]]*([^[:space:]]+).*/\1/p' "$run_dir/fetched.headers" | tail -n1)"
[[ $content_type == "$sample_type" ]] || fail "GET answered Content-Type '$content_type', expected $sample_type"

out_dir="${SEAMPATH_SAMPLE_OUT:-$repo/sample-job-output}"
lib="$repo/deploy/lib"  # the sample job's request builders, shared with the jobs e2e test and benchmark
mkdir -p "$out_dir"
workpiece="$build_dir/tools/workpiece/seampath-workpiece"
"$workpiece" tjoint "$run_dir/tjoint.ply"
"$workpiece" tjoint --web-skew-deg 2 "$run_dir/tjoint-skewed.ply"
"$workpiece" cell "$run_dir/cell.json"
"$workpiece" cell --deformed "$run_dir/cell-deformed.json"
cad_id="$(upload "$run_dir/tjoint.ply" application/x-ply)"

# welding_job NAME REAL_PART_PLY CELL_JSON EXPECT: simulates the scan of the real part where it
# really lies, submits the job with the nominal CAD, waits for it and prints what it found.
welding_job() {
  local name=$1 part=$2 cell_file=$3 expect=$4 cell real_id sim image request accepted job_id job state
  cell="$(cat "$cell_file")"
  real_id="$(upload "$part" application/x-ply)"
  # The scanner: the scan service's simulator renders what the structured-light camera would
  # capture of the real part (noise σ = 2 grey levels).
  sim="$(call POST "$SEAMPATH_SCAN_URL/v1/scans/simulate" \
    "$(jq -c --arg mesh "$real_id" --argjson seed 7 -f "$lib/tjoint-simulate.jq" <<<"$cell")")"
  image="$(jq -r .image <<<"$sim")"
  request="$(jq -c --arg cad "$cad_id" --arg image "$image" --arg mode cad -f "$lib/tjoint-job.jq" <<<"$cell")"
  local t0=$SECONDS
  accepted="$(call POST "$orch/v1/jobs" "$request")"
  job_id="$(jq -r .id <<<"$accepted")"
  echo "job $job_id submitted ($name)"
  job="$(wait_job "$job_id" 120 0.2)"
  state="$(jq -r .state <<<"$job")"
  echo "state:     $state after $((SECONDS - t0)) s"
  echo "steps:     $(jq -r -f "$lib/step-times.jq" <<<"$job")"
  [[ $state == succeeded || $state == flagged ]] || fail "job $job_id ended $state: $(jq -c .error <<<"$job")"
  local errors  # each control point's distance from the true seam point, mm
  errors="$(jq -c --argjson truth "$(jq -c .true_seam_points <<<"$cell")" -f "$lib/seam-errors.jq" <<<"$job")"
  jq -r --argjson errors "$errors" '.result |
    "verdict:   \(.verdict)",
    "RMSE:      global \(.global_rmse_mm * 1000 | round / 1000) mm, local \(.local_rmse_mm * 1000 | round / 1000) mm (thresholds 0.3 / 0.3)",
    (.control_points | to_entries[] | .key as $k | .value as $c |
      "control point \($k): deviation \($c.deviation_mm * 1000 | round / 1000) mm, \($errors[$k] * 1000 | round / 1000) mm from the true seam point"),
    (.reasons // [] | .[] | "reason:    \(.message // .)")' <<<"$job"
  local verdict
  verdict="$(jq -r .result.verdict <<<"$job")"
  [[ $verdict == "$expect" ]] || fail "job $job_id ($name): verdict $verdict, expected $expect"
  if [[ $expect == proceed ]]; then
    # Every translated control point within 0.3 mm of where the seam really is.
    jq -e 'all(. < 0.3)' <<<"$errors" >/dev/null ||
      fail "a control point is more than 0.3 mm from the true seam point"
    local key file
    for key in $(jq -r '.result.programs | keys[]' <<<"$job"); do
      case $key in rapid) file=SEAMPATH.mod ;; krl_src) file=seampath.src ;; krl_dat) file=seampath.dat ;;
        xml) file=seampath.xml ;; json) file=seampath.json ;; ls) file=SEAMPATH.LS ;; csv) file=seampath.csv ;; *) file=$key ;; esac
      curl -fsS -m 30 "${auth[@]}" -o "$out_dir/$file" "$orch/v1/artifacts/$(jq -r ".result.programs.$key" <<<"$job")" ||
        fail "download of the $key program failed"
      echo "program:   $key → $out_dir/$file"
    done
    [[ -s $out_dir/SEAMPATH.mod ]] || fail "no RAPID program was written"
    # The RAPID weld targets are the translated control points (work object = base frame).
    local welds
    welds="$(sed -n -E 's/.*CONST robtarget pWeld[0-9]+ := \[\[([^]]*)\].*/[\1]/p' "$out_dir/SEAMPATH.mod" | jq -s -c .)"
    jq -e --argjson welds "$welds" '.result.control_points as $c | ($welds | length) == ($c | length) and
        ([range($c | length) as $k | range(3) as $i | ($welds[$k][$i] - $c[$k].translated[$i]) | fabs] | max) < 1e-3' \
      <<<"$job" >/dev/null || fail "the RAPID weld robtargets are not the translated control points: $welds"
    echo "RAPID:     $(grep -c "CONST robtarget" "$out_dir/SEAMPATH.mod") robtargets; the $(jq length <<<"$welds") weld targets are the translated control points"
  else
    [[ "$(jq '.result.programs | length' <<<"$job")" == 0 ]] || fail "a flagged job must export nothing"
    echo "programs:  none (flagged)"
  fi
}

step "sample job: welding job on the sample T-joint, off its nominal pose by 1° and 2.5 mm"
welding_job "T-joint" "$run_dir/tjoint.ply" "$run_dir/cell.json" proceed

# A viewer (the HMI on a shop-floor screen) reads jobs but cannot submit one.
viewer=(-H "Authorization: Bearer ${SEAMPATH_VIEWER_TOKEN:?}")
code="$(curl -sS -m 10 "${viewer[@]}" -o /dev/null -w '%{http_code}' "$orch/v1/jobs")"
[[ $code == 200 ]] || fail "a viewer listing jobs got $code, expected 200"
code="$(curl -sS -m 10 "${viewer[@]}" -o /dev/null -w '%{http_code}' -X POST -H 'Content-Type: application/json' \
  --data-binary '{}' "$orch/v1/jobs")"
[[ $code == 403 ]] || fail "a viewer submitting a job got $code, expected 403"
echo "viewer:    lists jobs (200), may not submit one (403)"

step "sample job: the same job on a deformed part (web skewed 2° on the flange)"
welding_job "deformed T-joint" "$run_dir/tjoint-skewed.ply" "$run_dir/cell-deformed.json" flagged

step "outcome"
echo "services (all healthy):"
for name in orchestrator cad scan registration export; do
  echo "  ${health[$name]}"
done
echo "artifact round trip: $(basename "$sample"), $size bytes, $sample_type; sha256 and bytes identical"
echo "welding job: T-joint proceeds with programs in $out_dir; the deformed T-joint is flagged"
