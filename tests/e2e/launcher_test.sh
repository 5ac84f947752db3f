#!/usr/bin/env bash
# End-to-end test of deploy/launch.sh: all five services on ephemeral loopback ports.
#   tests/e2e/launcher_test.sh BUILD_DIR
# Starts the stack, checks each /healthz names its service, checks the wiring of the URLs,
# round-trips bytes through the orchestrator's artifact store, and checks that
# `launch.sh stop` reports exit 0 (graceful SIGTERM) for all five. Whatever happens, the
# services are stopped and the temporary directory removed. Exit 0 pass, 1 fail.
set -euo pipefail

build_dir="${1:?usage: launcher_test.sh BUILD_DIR}"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
# shellcheck source=deploy/lib/common.sh
. "$repo/deploy/lib/common.sh"  # pass, fail, fatal, json_field, url_key, ...
launch="$repo/deploy/launch.sh"
services=(orchestrator cad scan registration export)

work="$(mktemp -d "${TMPDIR:-/tmp}/seampath-launcher-test.XXXXXX")"
run_dir="$work/run"
started=0
stopped=0

cleanup() {
  local rc=$1 name
  trap - EXIT INT TERM
  if ((started && !stopped)); then
    echo "cleanup: stopping the services" >&2
    "$launch" stop --run-dir "$run_dir" >&2 || true
  fi
  if ((rc != 0)); then
    for name in "${services[@]}"; do log_tail "$run_dir/$name.log" 15 "$name.log"; done
  fi
  rm -rf "$work"
  exit "$rc"
}
trap_cleanup

# flag_value PID FLAG: the argument after FLAG on the process's command line.
flag_value() {
  local -a argv
  local i
  mapfile -d '' -t argv <"/proc/$1/cmdline"
  for ((i = 0; i + 1 < ${#argv[@]}; i++)); do
    [[ ${argv[$i]} == "$2" ]] && { echo "${argv[$((i + 1))]}"; return 0; }
  done
  return 1
}

# Hermetic: no SEAMPATH_* setting of the caller (tokens, a directory, ports) reaches the services.
unset_seampath_env

command -v curl >/dev/null || fatal "curl not found (deploy/install-deps.sh installs it)"
for name in "${services[@]}"; do
  [[ -x $build_dir/services/$name/seampath-$name ]] ||
    fatal "missing $build_dir/services/$name/seampath-$name (build the default target first)"
done

# 1. Start on ephemeral ports.
started=1
if ! env_file="$("$launch" start --build-dir "$build_dir" --run-dir "$run_dir" --base-port 0)"; then
  started=0  # launch.sh has already stopped the services it started
  fatal "launch.sh start failed"
fi
[[ $env_file == "$run_dir/seampath.env" && -f $env_file ]] ||
  fatal "launch.sh start printed '$env_file', expected the env file $run_dir/seampath.env"
load_env_file "$env_file"
pass "launch.sh start --base-port 0: env file $env_file"

# 2. URLs on loopback, distinct ports, and every /healthz names its own service.
declare -A seen_port=()
for name in "${services[@]}"; do
  key="$(url_key "$name")"
  url="${!key:-}"
  if [[ ! $url =~ ^http://127\.0\.0\.1:([0-9]+)$ ]]; then
    fail "$key is '$url', expected http://127.0.0.1:PORT"
    continue
  fi
  port="${BASH_REMATCH[1]}"
  [[ -z ${seen_port[$port]:-} ]] || fail "$name and ${seen_port[$port]} share port $port"
  seen_port[$port]=$name
  [[ "$(cat "$run_dir/$name.port")" == "$port" ]] || fail "$name.port does not match $key"
  body="$(curl -sS -m 5 -w '\n%{http_code}' "$url/healthz")" || { fail "GET $url/healthz: curl failed"; continue; }
  code="${body##*$'\n'}"
  body="${body%$'\n'*}"
  if [[ $code == 200 && "$(json_field service "$body")" == "$name" && "$(json_field status "$body")" == ok &&
    "$(json_field version "$body")" =~ ^[0-9]+\.[0-9]+\.[0-9]+ ]]; then
    pass "$name /healthz on port $port: $body"
  else
    fail "$name GET $url/healthz answered $code: $body"
  fi
done

# 3. Wiring: compute services point at the orchestrator, the orchestrator at each of them.
orch_pid="$(cat "$run_dir/orchestrator.pid")"
for name in cad scan registration export; do
  pid="$(cat "$run_dir/$name.pid")"
  got="$(flag_value "$pid" --artifacts-url || true)"
  [[ $got == "$SEAMPATH_ORCHESTRATOR_URL" ]] ||
    fail "$name --artifacts-url is '$got', expected $SEAMPATH_ORCHESTRATOR_URL"
  key="$(url_key "$name")"
  got="$(flag_value "$orch_pid" "--$name-url" || true)"
  [[ $got == "${!key}" ]] || fail "orchestrator --$name-url is '$got', expected ${!key}"
done
got="$(flag_value "$orch_pid" --data-dir || true)"
[[ $got == "$run_dir/data" ]] || fail "orchestrator --data-dir is '$got', expected $run_dir/data"
((failures)) || pass "services are wired to each other's actual URLs"

# 4. A second start on a run dir whose services are running is refused and changes nothing.
if "$launch" start --build-dir "$build_dir" --run-dir "$run_dir" --base-port 0 >/dev/null 2>"$work/second.err"; then
  fail "a second launch.sh start on a live run dir succeeded"
elif ! grep -q "still running" "$work/second.err"; then
  fail "second start refused without saying why: $(cat "$work/second.err")"
else
  pass "a second start on a live run dir is refused"
fi

# 5. Artifacts: upload bytes (NULs and all 256 byte values included), read them back identical.
payload="$work/payload.bin"
{
  for ((i = 0; i < 256; i++)); do printf '%b' "\\0$(printf '%03o' "$i")"; done
  head -c 200000 /dev/urandom
} >"$payload"
size="$(wc -c <"$payload" | tr -d ' ')"
expected_id="sha256:$(sha256sum "$payload" | cut -d' ' -f1)"
orch="$SEAMPATH_ORCHESTRATOR_URL"
response="$(curl -sS -m 30 -X POST -H 'Content-Type: application/octet-stream' --data-binary "@$payload" \
  -w '\n%{http_code}' "$orch/v1/artifacts")" || fatal "POST $orch/v1/artifacts: curl failed"
code="${response##*$'\n'}"
body="${response%$'\n'*}"
id="$(json_field id "$body")"
if [[ $code == 201 && $id == "$expected_id" && "$(json_field size "$body")" == "$size" ]]; then
  pass "POST /v1/artifacts: 201 $body"
else
  fail "POST /v1/artifacts answered $code: $body (expected 201, id $expected_id, size $size)"
fi
code="$(curl -sS -m 30 -o "$work/fetched.bin" -w '%{http_code}' "$orch/v1/artifacts/$expected_id")" ||
  fatal "GET $orch/v1/artifacts/$expected_id: curl failed"
if [[ $code == 200 ]] && cmp -s "$payload" "$work/fetched.bin"; then
  pass "GET /v1/artifacts/{id}: 200, $size bytes identical"
else
  fail "GET /v1/artifacts/$expected_id answered $code with $(wc -c <"$work/fetched.bin") bytes, not the upload"
fi
response="$(curl -sS -m 30 -X POST -H 'Content-Type: application/octet-stream' --data-binary "@$payload" \
  -w '\n%{http_code}' "$orch/v1/artifacts")" || fatal "POST $orch/v1/artifacts (again): curl failed"
code="${response##*$'\n'}"
body="${response%$'\n'*}"
if [[ $code == 20[01] && "$(json_field id "$body")" == "$expected_id" ]]; then
  pass "the same bytes uploaded again give the same id ($code)"
else
  fail "second upload of the same bytes answered $code: $body"
fi

# 6. Stop: SIGTERM, every service exits 0, no process is left.
stopped=1
stop_rc=0
stop_out="$("$launch" stop --run-dir "$run_dir" 2>&1)" || stop_rc=$?
while IFS= read -r line; do echo "    stop: $line"; done <<<"$stop_out"
for name in "${services[@]}"; do
  if grep -Eq "^$name pid [0-9]+: exit 0$" <<<"$stop_out"; then
    pass "$name stopped gracefully (exit 0)"
  else
    fail "$name did not exit 0 on SIGTERM: $(grep -E "^$name " <<<"$stop_out" || echo 'not reported')"
  fi
  pid="$(cat "$run_dir/$name.pid")"
  if is_service_process "$pid" "$name"; then
    fail "$name (pid $pid) still running after stop"
    kill -KILL "$pid" 2>/dev/null || true
  fi
done
((stop_rc == 0)) || fail "launch.sh stop exited $stop_rc"

if ((failures)); then
  echo "launcher_test: $failures check(s) failed" >&2
  exit 1
fi
echo "launcher_test: all checks passed"
