#!/usr/bin/env bash
# Local launcher: runs the five seampath services (DESIGN.md §5) as background processes on
# 127.0.0.1, wired to each other, without Docker.
#
#   deploy/launch.sh start [--build-dir DIR] [--run-dir DIR] [--base-port N] [--timeout S] [--auth]
#   deploy/launch.sh stop  --run-dir DIR [--timeout S]
#   deploy/launch.sh status --run-dir DIR
#
# start
#   --build-dir DIR  CMake build tree holding services/<name>/seampath-<name> (default: build/)
#   --run-dir DIR    where pids, ports, logs and the orchestrator's data go (default: a fresh
#                    mktemp -d); refused while services recorded there are still running
#   --base-port N    orchestrator on N, cad N+1, scan N+2, registration N+3, export N+4
#                    (default 8080); 0 = every service on an ephemeral port
#   --timeout S      how long to wait for every service to answer GET /healthz (default 30)
#   --auth           generate bearer tokens (run dir file `tokens`, mode 600): the orchestrator
#                    gets --tokens-file with an operator and a viewer token, the compute services
#                    the operator token for its artifact API (--artifacts-token); the env file
#                    then also holds SEAMPATH_TOKEN (operator) and SEAMPATH_VIEWER_TOKEN. The
#                    compute services stay open: they listen on loopback only.
#   On success the last (and only) line on stdout is the path of an env file
#   (KEY=VALUE lines: SEAMPATH_RUN_DIR, SEAMPATH_ORCHESTRATOR_URL, SEAMPATH_CAD_URL,
#   SEAMPATH_SCAN_URL, SEAMPATH_REGISTRATION_URL, SEAMPATH_EXPORT_URL); load it with
#   `set -a; . "$env_file"; set +a`. Progress and errors go to stderr. On failure the services
#   already started are stopped again, and the error names the service and shows its log tail.
#
# stop
#   Sends SIGTERM to every service recorded in the run dir at once, waits up to --timeout
#   seconds (default 10) for them to exit, then SIGKILLs what is left. Prints one line per
#   service, "<name> pid <pid>: exit <code>", and exits 0 only if every service exited 0.
#   Stopping again reports the recorded exit codes.
#
# status
#   One line per service: running (pid, URL) or not (its exit code); exits 0 only if all run.
#
# Run dir layout: <name>.pid (the service's pid), <name>.port, <name>.out (its stdout, the
# "listening on HOST:PORT" line), <name>.log (its stderr: the log), <name>.health (its last
# /healthz body), <name>.rc (its exit code, written once it has exited), data/ (the
# orchestrator's --data-dir), seampath.env.
#
# How ports are resolved. Compute services need the orchestrator's URL (--artifacts-url) and
# the orchestrator needs theirs (--cad-url, ...), so with fixed ports every URL is known up
# front. With --base-port 0 one port must be known before its process binds it; we choose the
# orchestrator's: a throwaway seampath-export binds port 0, prints the port the kernel gave it
# and is stopped; the four compute services then start on --port 0 with --artifacts-url of
# that port, their actual ports are read from their "listening on" lines, and the orchestrator
# starts last on the reserved port with their actual URLs. (The compute services only parse
# --artifacts-url at start-up; they do not call the orchestrator until a request needs an
# artifact.) Another process may take the reserved port in the moment between the probe and
# the orchestrator's bind; if the orchestrator then fails with "address in use", the whole start
# is retried (3 attempts). Wiring flags are given on the command line, which wins over the
# SEAMPATH_* environment; SEAMPATH_ARTIFACTS_DIR is removed from the services' environment
# because a directory would win over --artifacts-url. Other SEAMPATH_* settings (tokens, log
# level) pass through.
set -euo pipefail

readonly SERVICES=(orchestrator cad scan registration export)
readonly COMPUTE=(cad scan registration export)
# Transparent huge pages for glibc's malloc unless the caller set its own tunables (page faults
# dominate a 1M-point request on small VMs: README, Conventions and decisions).
export GLIBC_TUNABLES="${GLIBC_TUNABLES:-glibc.malloc.hugetlb=1}"
readonly HOST=127.0.0.1

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=deploy/lib/common.sh
. "$repo_root/deploy/lib/common.sh"  # url_key, listening_port, is_service_process

log() { echo "launch.sh: $*" >&2; }
die() { echo "launch.sh: error: $*" >&2; exit 1; }

# usage 0: the whole header on stdout (--help); usage: the synopsis on stderr, exit 2.
usage() {
  if [[ ${1:-2} == 0 ]]; then
    sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}"
    exit 0
  fi
  sed -n 's/^#   \(deploy\/launch.sh .*\)/usage: \1/p' "${BASH_SOURCE[0]}" >&2
  echo "(deploy/launch.sh --help for the details)" >&2
  exit 2
}

is_uint() { [[ $1 =~ ^[0-9]+$ ]]; }

# Offset of a service from the base port: its index in SERVICES.
port_offset() {
  local i
  for i in "${!SERVICES[@]}"; do
    [[ ${SERVICES[$i]} == "$1" ]] && { echo "$i"; return 0; }
  done
  return 1
}

binary_of() { echo "$build_dir/services/$1/seampath-$1"; }

# The pid recorded for a service, if that process is still alive and is that service.
live_pid() {
  local name=$1 pid
  [[ -f $run_dir/$name.pid ]] || return 1
  pid="$(cat "$run_dir/$name.pid")"
  is_uint "$pid" || return 1
  # Guard against a recycled pid: the process must still be our binary.
  is_service_process "$pid" "$name" || return 1
  echo "$pid"
}

log_tail() {
  local name=$1 f
  for f in "$run_dir/$name.log" "$run_dir/$name.out"; do
    if [[ -s $f ]]; then
      echo "launch.sh: last lines of $f:" >&2
      tail -n 20 "$f" | sed 's/^/    /' >&2
    fi
  done
}

# start_service NAME PORT ARGS...: runs the binary in the background through a small wrapper
# that records its pid and, once it exits, its exit code. All descriptors are redirected so
# that no caller's pipe (a $(...) or CTest) is held open by the service.
start_service() {
  local name=$1 port=$2 bin i
  shift 2
  bin="$(binary_of "$name")"
  rm -f "$run_dir/$name".{pid,rc,out,log,port}
  (
    unset SEAMPATH_ARTIFACTS_DIR
    "$bin" --bind "$HOST" --port "$port" "$@" </dev/null >"$run_dir/$name.out" 2>"$run_dir/$name.log" &
    child=$!
    echo "$child" >"$run_dir/$name.pid.tmp" && mv "$run_dir/$name.pid.tmp" "$run_dir/$name.pid"
    rc=0
    wait "$child" || rc=$?
    echo "$rc" >"$run_dir/$name.rc.tmp" && mv "$run_dir/$name.rc.tmp" "$run_dir/$name.rc"
  ) </dev/null >/dev/null 2>&1 &
  for ((i = 0; i < 100; i++)); do
    [[ -f $run_dir/$name.pid ]] && return 0
    sleep 0.05
  done
  fail_msg="$name: the launcher wrapper did not record a pid"
  return 1
}

# wait_listening NAME: waits for the "listening on HOST:PORT" line; sets listened_port.
wait_listening() {
  local name=$1
  while :; do
    if listened_port="$(listening_port "$run_dir/$name.out")"; then
      echo "$listened_port" >"$run_dir/$name.port"
      return 0
    fi
    if [[ -f $run_dir/$name.rc ]]; then
      fail_msg="$name exited with code $(cat "$run_dir/$name.rc") before listening"
      return 1
    fi
    if ((SECONDS >= deadline)); then
      fail_msg="$name printed no 'listening on' line within ${timeout}s"
      return 1
    fi
    sleep 0.05
  done
}

# wait_healthy NAME PORT: GET /healthz must answer 200 naming the service.
wait_healthy() {
  local name=$1 port=$2 body code
  while :; do
    code="$(curl -sS -m 2 -o "$run_dir/$name.health" -w '%{http_code}' "http://$HOST:$port/healthz" 2>/dev/null || true)"
    body="$(cat "$run_dir/$name.health" 2>/dev/null || true)"
    if [[ $code == 200 ]]; then
      if [[ $body =~ \"service\"[[:space:]]*:[[:space:]]*\"$name\" ]]; then
        return 0
      fi
      fail_msg="$name: GET http://$HOST:$port/healthz answered for another service: $body"
      return 1
    fi
    if [[ -f $run_dir/$name.rc ]]; then
      fail_msg="$name exited with code $(cat "$run_dir/$name.rc") before it was healthy"
      return 1
    fi
    if ((SECONDS >= deadline)); then
      fail_msg="$name: GET http://$HOST:$port/healthz did not answer 200 within ${timeout}s (last status: ${code:-none})"
      return 1
    fi
    sleep 0.1
  done
}

# reserve_port: a port the kernel handed out for port 0, released again (see the header).
reserve_port() {
  local probe="$run_dir/port-probe" pid port="" i
  rm -rf "$probe" && mkdir -p "$probe"
  "$(binary_of export)" --bind "$HOST" --port 0 --artifacts-dir "$probe" --access-log false \
    --log-level error </dev/null >"$probe/out" 2>"$probe/log" &
  pid=$!
  for ((i = 0; i < 200; i++)); do
    port="$(listening_port "$probe/out")" && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.05
  done
  # SIGKILL: the probe has served nothing, and a clean shutdown is not what it is for.
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  rm -rf "$probe"
  [[ -n $port ]] || { fail_msg="could not reserve an ephemeral port (probe with seampath-export failed)"; return 1; }
  reserved_port=$port
}

# One attempt at starting all five; on failure sets fail_msg/fail_service and returns 1.
launch_all() {
  local name port orch_port
  declare -gA ports=()
  fail_service=""
  if ((base_port == 0)); then
    reserve_port || return 1
    orch_port=$reserved_port
  else
    orch_port=$base_port
  fi
  local artifacts_url="http://$HOST:$orch_port"
  local -a compute_auth=() orch_auth=()
  if ((auth)); then
    compute_auth=(--artifacts-token "$operator_token")
    orch_auth=(--tokens-file "$run_dir/tokens")
  fi

  for name in "${COMPUTE[@]}"; do
    port=0
    ((base_port == 0)) || port=$((base_port + $(port_offset "$name")))
    fail_service=$name
    start_service "$name" "$port" --artifacts-url "$artifacts_url" ${compute_auth[@]+"${compute_auth[@]}"} || return 1
    wait_listening "$name" || return 1
    ports[$name]=$listened_port
    log "$name: listening on $HOST:$listened_port (pid $(cat "$run_dir/$name.pid"))"
  done

  fail_service=orchestrator
  mkdir -p "$run_dir/data"
  start_service orchestrator "$orch_port" --data-dir "$run_dir/data" \
    --cad-url "http://$HOST:${ports[cad]}" --scan-url "http://$HOST:${ports[scan]}" \
    --registration-url "http://$HOST:${ports[registration]}" \
    --export-url "http://$HOST:${ports[export]}" ${orch_auth[@]+"${orch_auth[@]}"} || return 1
  wait_listening orchestrator || return 1
  ports[orchestrator]=$listened_port
  log "orchestrator: listening on $HOST:$listened_port (pid $(cat "$run_dir/orchestrator.pid"))"

  for name in "${SERVICES[@]}"; do
    fail_service=$name
    wait_healthy "$name" "${ports[$name]}" || return 1
    log "$name: healthy: $(cat "$run_dir/$name.health")"
  done
  fail_service=""
}

write_env_file() {
  local f="$run_dir/seampath.env" name
  {
    echo "# seampath services started by deploy/launch.sh; stop: deploy/launch.sh stop --run-dir $run_dir"
    printf '%s=%q\n' SEAMPATH_RUN_DIR "$run_dir"
    for name in "${SERVICES[@]}"; do
      printf '%s=%q\n' "$(url_key "$name")" "http://$HOST:${ports[$name]}"
    done
    if ((auth)); then
      printf '%s=%q\n' SEAMPATH_TOKEN "$operator_token" SEAMPATH_VIEWER_TOKEN "$viewer_token"
    fi
  } >"$f.tmp"
  mv "$f.tmp" "$f"
  echo "$f"
}

cmd_start() {
  build_dir="$repo_root/build"
  run_dir=""
  base_port=8080
  timeout=30
  auth=0
  while (($#)); do
    case $1 in
      --build-dir) build_dir=${2:?--build-dir needs a value}; shift 2 ;;
      --run-dir) run_dir=${2:?--run-dir needs a value}; shift 2 ;;
      --base-port) base_port=${2:?--base-port needs a value}; shift 2 ;;
      --timeout) timeout=${2:?--timeout needs a value}; shift 2 ;;
      --auth) auth=1; shift ;;
      -h | --help) usage 0 ;;
      *) log "start: unknown argument '$1'"; usage ;;
    esac
  done
  if ! is_uint "$base_port" || ((10#$base_port > 65531)); then
    die "--base-port must be 0 or 1..65531, got '$base_port'"
  fi
  base_port=$((10#$base_port))
  if ! is_uint "$timeout" || ((10#$timeout == 0)); then
    die "--timeout must be a positive integer, got '$timeout'"
  fi
  timeout=$((10#$timeout))
  command -v curl >/dev/null || die "curl not found (deploy/install-deps.sh installs it)"
  build_dir="$(cd "$build_dir" 2>/dev/null && pwd)" || die "build dir not found"
  local name
  for name in "${SERVICES[@]}"; do
    [[ -x $(binary_of "$name") ]] ||
      die "missing $(binary_of "$name") (build first: cmake --build $build_dir)"
  done
  if [[ -z $run_dir ]]; then
    run_dir="$(mktemp -d "${TMPDIR:-/tmp}/seampath-run.XXXXXX")"
  else
    mkdir -p "$run_dir"
  fi
  run_dir="$(cd "$run_dir" && pwd)"
  for name in "${SERVICES[@]}"; do
    if pid="$(live_pid "$name")"; then
      die "$name (pid $pid) recorded in $run_dir is still running; stop it first: $0 stop --run-dir $run_dir"
    fi
  done
  # State of an earlier run in this dir would be mistaken for this one's.
  for name in "${SERVICES[@]}"; do
    rm -f "$run_dir/$name".{pid,rc,out,log,port,health}
  done
  rm -f "$run_dir/seampath.env"
  operator_token="" viewer_token=""
  if ((auth)); then
    operator_token="$(od -An -tx1 -N16 /dev/urandom | tr -d ' \n')"
    viewer_token="$(od -An -tx1 -N16 /dev/urandom | tr -d ' \n')"
    (umask 077 && printf '# generated by deploy/launch.sh --auth\n%s operator\n%s viewer\n' \
      "$operator_token" "$viewer_token" >"$run_dir/tokens")
  fi

  log "starting services from $build_dir, run dir $run_dir, ports: $( ((base_port == 0)) && echo ephemeral || echo "$base_port..$((base_port + 4))")"
  trap 'log "interrupted; stopping the services already started"; stop_all 10 >&2 || true; exit 130' INT
  trap 'log "terminated; stopping the services already started"; stop_all 10 >&2 || true; exit 143' TERM
  deadline=$((SECONDS + timeout))
  local attempt=1
  while :; do
    fail_msg=""
    if launch_all; then
      break
    fi
    local retry=0
    if ((base_port == 0 && attempt < 3)) && [[ $fail_service == orchestrator ]] &&
      grep -qi 'address already in use' "$run_dir/orchestrator.log" 2>/dev/null; then
      retry=1
    fi
    if ((retry)); then
      log "the orchestrator's reserved port was taken meanwhile; retrying (attempt $((attempt + 1)) of 3)"
      stop_all 5 >/dev/null 2>&1 || true
      attempt=$((attempt + 1))
      deadline=$((SECONDS + timeout))
      continue
    fi
    echo "launch.sh: error: ${fail_msg:-start failed}" >&2
    [[ -n $fail_service ]] && log_tail "$fail_service"
    log "stopping the services already started"
    stop_all 10 >&2 || true
    exit 1
  done
  trap - INT TERM
  write_env_file
}

# stop_all TIMEOUT: SIGTERM all, wait, SIGKILL the rest; prints one line per service.
stop_all() {
  local grace=$1 name pid status=0 any=0
  declare -A pids=() killed=() was_running=()
  for name in "${SERVICES[@]}"; do
    [[ -f $run_dir/$name.pid ]] || continue
    any=1
    pids[$name]="$(cat "$run_dir/$name.pid")"
    if pid="$(live_pid "$name")"; then
      was_running[$name]=1
      kill -TERM "$pid" 2>/dev/null || true
    fi
  done
  ((any)) || { log "no services recorded in $run_dir"; return 1; }

  local stop_deadline=$((SECONDS + grace)) pending
  while :; do
    pending=0
    for name in "${!pids[@]}"; do
      [[ -f $run_dir/$name.rc ]] && continue
      live_pid "$name" >/dev/null && pending=1
    done
    ((pending)) || break
    ((SECONDS >= stop_deadline)) && break
    sleep 0.1
  done
  for name in "${!pids[@]}"; do
    if [[ ! -f $run_dir/$name.rc ]] && pid="$(live_pid "$name")"; then
      kill -KILL "$pid" 2>/dev/null || true
      killed[$name]=1
    fi
  done
  # Give the wrappers a moment to record the exit codes of what just ended.
  local i
  for ((i = 0; i < 30; i++)); do
    pending=0
    for name in "${!pids[@]}"; do
      [[ -f $run_dir/$name.rc ]] || pending=1
    done
    ((pending)) || break
    sleep 0.1
  done

  local rc note
  for name in "${SERVICES[@]}"; do
    [[ -n ${pids[$name]:-} ]] || continue
    note=""
    [[ -n ${killed[$name]:-} ]] && note=" (SIGKILL: still running ${grace}s after SIGTERM)"
    [[ -z ${was_running[$name]:-} ]] && note="${note} (had already exited)"
    if [[ -f $run_dir/$name.rc ]]; then
      rc="$(cat "$run_dir/$name.rc")"
      echo "$name pid ${pids[$name]}: exit $rc$note"
      [[ $rc == 0 ]] || status=1
    else
      echo "$name pid ${pids[$name]}: exit unknown (no exit code recorded)$note"
      status=1
    fi
  done
  return "$status"
}

cmd_stop() {
  run_dir=""
  local grace=10
  while (($#)); do
    case $1 in
      --run-dir) run_dir=${2:?--run-dir needs a value}; shift 2 ;;
      --timeout) grace=${2:?--timeout needs a value}; shift 2 ;;
      -h | --help) usage 0 ;;
      *) log "stop: unknown argument '$1'"; usage ;;
    esac
  done
  [[ -n $run_dir ]] || die "stop needs --run-dir DIR"
  [[ -d $run_dir ]] || die "run dir $run_dir not found"
  is_uint "$grace" || die "--timeout must be a non-negative integer, got '$grace'"
  run_dir="$(cd "$run_dir" && pwd)"
  stop_all "$grace"
}

cmd_status() {
  run_dir=""
  while (($#)); do
    case $1 in
      --run-dir) run_dir=${2:?--run-dir needs a value}; shift 2 ;;
      -h | --help) usage 0 ;;
      *) log "status: unknown argument '$1'"; usage ;;
    esac
  done
  [[ -n $run_dir && -d $run_dir ]] || die "status needs an existing --run-dir DIR"
  run_dir="$(cd "$run_dir" && pwd)"
  local name pid port status=0
  for name in "${SERVICES[@]}"; do
    [[ -f $run_dir/$name.pid ]] || continue
    port="$(cat "$run_dir/$name.port" 2>/dev/null || echo '?')"
    if pid="$(live_pid "$name")"; then
      echo "$name pid $pid: running on http://$HOST:$port"
    else
      echo "$name: not running (exit $(cat "$run_dir/$name.rc" 2>/dev/null || echo unknown))"
      status=1
    fi
  done
  return "$status"
}

case ${1:-} in
  start) shift; cmd_start "$@" ;;
  stop) shift; cmd_stop "$@" ;;
  status) shift; cmd_status "$@" ;;
  -h | --help) usage 0 ;;
  *) usage ;;
esac
