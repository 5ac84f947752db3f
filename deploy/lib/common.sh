# shellcheck shell=bash
# Shell helpers shared by deploy/run-sample-job.sh, deploy/launch.sh and the end-to-end and
# benchmark scripts (tests/e2e, tests/bench). Source it (bash); it defines functions and the
# `failures` count (0 unless already set), runs nothing and sets no shell option:
#   . "$repo/deploy/lib/common.sh"
#
# What some helpers read from the caller:
#   orch     the orchestrator's URL (upload, job_state, wait_job)
#   auth     an array of curl arguments sent with every API call, e.g. the bearer token
#            (-H "Authorization: Bearer $SEAMPATH_TOKEN"); unset or empty: none
#   fatal    how call, upload and wait_job give up: the one below unless the caller defines
#            its own after sourcing (deploy/run-sample-job.sh does)
# shellcheck disable=SC2154  # orch and auth are the caller's

# --- reporting ---------------------------------------------------------------------------
# pass/fail report a check (fail counts into `failures` and goes on); fatal reports and exits 1.
failures=${failures:-0}
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
fatal() { echo "FAIL: $*" >&2; exit 1; }

# trap_cleanup: on exit the caller's `cleanup RC` runs (RC: the exit status); Ctrl-C and SIGTERM
# exit 130 and 143 through it. cleanup should start with `trap - EXIT INT TERM`.
trap_cleanup() {
  trap 'cleanup $?' EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
}

# log_tail FILE LINES [LABEL]: the last LINES lines of FILE on stderr under a heading naming it
# (LABEL, default FILE); nothing when FILE is missing or empty.
log_tail() {
  [[ -s $1 ]] || return 0
  echo "--- last lines of ${3:-$1} ---" >&2
  tail -n "$2" "$1" >&2
}

# require_tools TOOL...: fatal unless each is on PATH.
require_tools() {
  local tool
  for tool in "$@"; do command -v "$tool" >/dev/null || fatal "$tool not found (deploy/install-deps.sh installs it)"; done
}

# workpiece_tool BUILD_DIR: the path of the built seampath-workpiece; fatal when it is missing.
workpiece_tool() {
  local workpiece="$1/tools/workpiece/seampath-workpiece"
  [[ -x $workpiece ]] || fatal "missing $workpiece (build the default target first)"
  echo "$workpiece"
}

# --- the services' environment ------------------------------------------------------------
# unset_seampath_env: hermetic runs: no SEAMPATH_* setting of the caller (tokens, a directory,
# ports) reaches the services.
unset_seampath_env() {
  local var
  while IFS= read -r var; do unset "$var"; done < <(compgen -e | grep '^SEAMPATH_' || true)
}

# load_env_file FILE: exports the KEY=VALUE lines of the env file deploy/launch.sh start wrote.
load_env_file() {
  set -a
  # shellcheck source=/dev/null
  . "$1"
  set +a
}

# start_services BUILD_DIR RUN_DIR ERR_FILE [ARGS...]: deploy/launch.sh start of the five
# services on ephemeral loopback ports (ARGS passed on, e.g. --auth), its stderr in ERR_FILE and
# shown only when it fails (fatal); the env file it wrote (env_file) exported.
start_services() {
  local build=$1 run=$2 err=$3
  shift 3
  env_file="$("$(dirname "${BASH_SOURCE[0]}")/../launch.sh" start --build-dir "$build" --run-dir "$run" --base-port 0 "$@" 2>"$err")" ||
    { cat "$err" >&2; fatal "launch.sh start${*:+ $*} failed"; }
  load_env_file "$env_file"
}

# url_key NAME: the variable holding a service's URL in that env file (cad → SEAMPATH_CAD_URL).
url_key() { echo "SEAMPATH_$(echo "$1" | tr '[:lower:]' '[:upper:]')_URL"; }

# listening_port FILE: the port of the "listening on HOST:PORT" line a service prints on stdout
# once it listens; returns 1 while there is none.
listening_port() {
  local line
  line="$(grep -m1 -E '^listening on [^ ]+:[0-9]+$' "$1" 2>/dev/null)" || return 1
  echo "${line##*:}"
}

# is_service_process PID NAME: PID is alive and runs seampath-NAME (not a recycled pid).
is_service_process() {
  kill -0 "$1" 2>/dev/null && tr '\0' ' ' 2>/dev/null <"/proc/$1/cmdline" | grep -q "seampath-$2"
}

# machine_summary: "N cores, CPU model", for benchmark reports.
machine_summary() {
  echo "$(nproc) cores, $(awk '/model name/ {$1=$2=$3=""; print; exit}' /proc/cpuinfo | sed 's/^ *//')"
}

# --- the HTTP API -------------------------------------------------------------------------
# json_field NAME JSON: a top-level string or number field of a flat JSON object (without jq).
json_field() {
  sed -n -E "s/.*\"$1\"[[:space:]]*:[[:space:]]*(\"([^\"]*)\"|([0-9]+)).*/\2\3/p" <<<"$2"
}

# call METHOD URL [JSON]: a JSON API call with `auth`; prints the body; fatal unless 2xx.
call() {
  local out code
  out="$(curl -sS -m 60 ${auth[@]+"${auth[@]}"} -X "$1" -H 'Content-Type: application/json' ${3:+--data-binary "$3"} \
    -w '\n%{http_code}' "$2")" || fatal "$1 $2: curl failed"
  code="${out##*$'\n'}"
  [[ $code == 2* ]] || fatal "$1 $2 answered $code: ${out%$'\n'*}"
  printf '%s' "${out%$'\n'*}"
}

# upload FILE MEDIA_TYPE: stores FILE in the orchestrator's artifact store; prints its id.
upload() {
  local body
  body="$(curl -fsS -m 60 ${auth[@]+"${auth[@]}"} -X POST -H "Content-Type: $2" --data-binary "@$1" \
    "$orch/v1/artifacts")" || fatal "upload of $1 failed"
  jq -r .id <<<"$body"
}

# is_final STATE: a job state no job leaves.
is_final() { [[ $1 == succeeded || $1 == flagged || $1 == failed || $1 == cancelled ]]; }

# job_state ID: the job's state; "unreachable" while the orchestrator does not answer (a restart).
job_state() {
  curl -sS -m 10 ${auth[@]+"${auth[@]}"} "$orch/v1/jobs/$1" | jq -r '.state // "unreachable"' 2>/dev/null ||
    echo unreachable
}

# wait_job ID [TIMEOUT_S [POLL_S]]: polls GET /v1/jobs/ID every POLL_S seconds (default 0.1)
# until the job is final or TIMEOUT_S (default 120) have passed, and prints the job as last
# read. Polls the orchestrator does not answer (it may be restarting) are retried; fatal when
# no poll was answered.
wait_job() {
  local deadline=$((SECONDS + ${2:-120})) job="" read state
  while :; do
    if read="$(curl -fsS -m 10 ${auth[@]+"${auth[@]}"} "$orch/v1/jobs/$1" 2>/dev/null)"; then
      job=$read
      state="$(jq -r '.state // empty' <<<"$job" 2>/dev/null || true)"
      is_final "$state" && break
    fi
    ((SECONDS < deadline)) || break
    sleep "${3:-0.1}"
  done
  [[ -n $job ]] || fatal "GET $orch/v1/jobs/$1: no answer within ${2:-120} s"
  printf '%s' "$job"
}
