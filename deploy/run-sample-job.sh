#!/usr/bin/env bash
# The README's main command: installs the dependencies, builds the services, starts all five on
# loopback (deploy/launch.sh), checks their health, runs the sample job, and stops them again
# (also on failure or Ctrl-C). Exits non-zero on any failure, a non-graceful shutdown included.
#
#   deploy/run-sample-job.sh [--base-port N]     (default 8080; 0 = ephemeral ports)
#
# Build: Release, tests and benchmarks off, into build-release/ (kept apart from build/, which
# deploy/run-tests.sh configures with tests on, so neither invalidates the other).
#
# The sample job, for now: upload the tee-joint CAD mesh of the shared test data
# (../shared/data/weld_tee/8in10in_tee_01.ply) to the orchestrator's artifact store, fetch it
# back, check that the returned id is the sha256 of the bytes; then the CAD steps: load it in
# the cad service (metres → mm), pick two weld points, build their tool frames, and sample the
# surface visible from above; then the scan step: simulate the structured-light image of the tee
# and decode it back into points and a scanned mesh.
# The welding pipeline (POST /v1/jobs) joins here once the services implement it.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"

base_port=8080
while (($#)); do
  case $1 in
    --base-port) base_port=${2:?--base-port needs a value}; shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "run-sample-job.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

build_dir="$repo/build-release"
data_dir="$repo/../shared/data"
sample="$data_dir/weld_tee/8in10in_tee_01.ply"
sample_type="application/x-ply"  # PLY has no registered media type; the store keeps what we send

step() { printf '\n==> %s\n' "$*"; }
fail() { echo "run-sample-job.sh: FAILED: $*" >&2; exit 1; }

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
trap 'cleanup $?' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

step "installing dependencies (deploy/install-deps.sh)"
deploy/install-deps.sh

step "building (Release, into build-release/)"
build_start=$SECONDS
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DSEAMPATH_BUILD_TESTS=OFF -DSEAMPATH_BUILD_BENCH=OFF
cmake --build "$build_dir"
echo "build: $((SECONDS - build_start)) s"

[[ -f $sample ]] || fail "sample data not found: $sample (the shared test data lives in ../shared/data)"

step "starting the services on 127.0.0.1 (deploy/launch.sh)"
run_dir="$(mktemp -d "${TMPDIR:-/tmp}/seampath-sample.XXXXXX")"
started=1  # from here on, an interruption stops whatever was started
if ! env_file="$(deploy/launch.sh start --build-dir "$build_dir" --run-dir "$run_dir" --base-port "$base_port")"; then
  started=0  # launch.sh has already stopped the services it started
  fail "the services did not start (error above)"
fi
set -a
# shellcheck source=/dev/null
. "$env_file"
set +a

step "health"
declare -A health=()
for name in orchestrator cad scan registration export; do
  key="SEAMPATH_$(echo "$name" | tr '[:lower:]' '[:upper:]')_URL"
  url="${!key}"
  body="$(curl -fsS -m 5 "$url/healthz")" || fail "GET $url/healthz failed"
  [[ $body == *'"status":"ok"'* && $body == *"\"service\":\"$name\""* ]] ||
    fail "GET $url/healthz answered $body"
  health[$name]="$(printf '%-13s %-24s %s' "$name" "$url" "$body")"
done
echo "all ${#health[@]} services answer GET /healthz with status ok"

# json_field NAME JSON: the value of a top-level string or number field of a flat JSON object.
json_field() {
  sed -n -E "s/.*\"$1\"[[:space:]]*:[[:space:]]*(\"([^\"]*)\"|([0-9]+)).*/\2\3/p" <<<"$2"
}

step "sample job: artifact round trip of $(basename "$sample")"
orch="$SEAMPATH_ORCHESTRATOR_URL"
# With SEAMPATH_TOKENS set the services require a bearer token on /v1: use the first one.
auth=()
if [[ -n ${SEAMPATH_TOKENS:-} ]]; then
  auth=(-H "Authorization: Bearer ${SEAMPATH_TOKENS%%,*}")
fi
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

step "sample job: the CAD steps of the method on $(basename "$sample") (cad service)"
cad="$SEAMPATH_CAD_URL"
call() {  # call METHOD URL [JSON]: prints the body; fails unless 2xx
  local out code
  out="$(curl -sS -m 60 "${auth[@]}" -X "$1" -H 'Content-Type: application/json' ${3:+--data-binary "$3"} \
    -w '\n%{http_code}' "$2")" || fail "$1 $2: curl failed"
  code="${out##*$'\n'}"
  [[ $code == 2* ]] || fail "$1 $2 answered $code: ${out%$'\n'*}"
  printf '%s' "${out%$'\n'*}"
}
mesh="$(call POST "$cad/v1/meshes" "{\"artifact\": \"$id\", \"units\": \"m\"}")"
mesh_id="$(jq -r .mesh_id <<<"$mesh")"
echo "mesh:      $(jq -c '{triangles, vertices, bbox, warnings}' <<<"$mesh")"
# Two weld control points picked from above on the horizontal tube (top face at z = 25.4 mm).
rays='[{"origin":[100,0,400],"direction":[0,0,-1]},{"origin":[150,0,400],"direction":[0,0,-1]}]'
picks="$(call POST "$cad/v1/meshes/$mesh_id/pick" "{\"rays\": $rays}")"
echo "picks:     $(jq -c '[.hits[] | {p1, p2}]' <<<"$picks")"
[[ "$(jq '[.hits[] | select(.hit)] | length' <<<"$picks")" == 2 ]] || fail "the sample rays should both hit the tee"
path="$(call POST "$cad/v1/meshes/$mesh_id/path" "{\"rays\": $rays}")"
echo "frames:    $(jq -c '[.control_points[] | {weld: .weld.position, quaternion: .weld.quaternion, angles_deg: .weld.angles_deg}]' <<<"$path")"
visible="$(call POST "$cad/v1/meshes/$mesh_id/visible" \
  '{"view": {"orthographic": {"direction": [0, 0, -1]}}, "max_points": 5000, "seed": 1}')"
echo "visible:   $(jq -c . <<<"$visible")"

step "sample job: the scan step on a simulated structured-light image of the tee (scan service)"
scan="$SEAMPATH_SCAN_URL"
# The example scanner of the tests with a narrow working range around the tee's front face
# (d = 375 mm), so that each stripe peak has at most two candidate indices (DESIGN.md §4).
calibration='{"Ds":150,"Dp":400,"W":4,"P":0.0007142857142857143,"v0":511.5,"h0":639.5,"width":1280,"height":1024,"n_min":10,"n_max":70,"depth_range_mm":[370,380]}'
identity='{"position":[0,0,0],"quaternion":[1,0,0,0]}'
# The tee turned 90° about z (its tube along y) and lifted into the scanner's field of view.
tee_pose='{"position":[0,-54,40],"quaternion":[0.7071067811865476,0,0,0.7071067811865476]}'
simulated="$(call POST "$scan/v1/scans/simulate" "{\"mesh\": \"$id\", \"units\": \"m\", \"mesh_pose\": $tee_pose, \"calibration\": $calibration, \"robot_pose\": $identity, \"hand_eye\": $identity, \"options\": {\"noise_sigma\": 2}}")"
echo "simulated: $(jq -c . <<<"$simulated")"
decoded="$(call POST "$scan/v1/scans/decode" "{\"image\": $(jq .image <<<"$simulated"), \"calibration\": $calibration, \"robot_pose\": $identity, \"hand_eye\": $identity}")"
echo "decoded:   $(jq -c . <<<"$decoded")"
(( $(jq .points <<<"$decoded") > 1000 )) || fail "the simulated tee should decode to thousands of points"

step "outcome"
echo "services (all healthy):"
for name in orchestrator cad scan registration export; do
  echo "  ${health[$name]}"
done
echo "sample job: artifact $id"
echo "  $(basename "$sample"): $size bytes, $sample_type; uploaded, fetched back, sha256 and bytes identical"
echo "cad: mesh $mesh_id, 2 control points with tool frames, $(jq .count <<<"$visible") visible-surface samples ($(jq -r .cloud <<<"$visible"))"
echo "scan: simulated image of the tee decoded to $(jq .points <<<"$decoded") points on $(jq .report.stripes_found <<<"$decoded") stripes ($(jq -r .cloud <<<"$decoded"))"
echo "  (registration, export and jobs land with issues 5-7; the sample job runs what exists)"
