#!/usr/bin/env bash
# HTTP benchmark (issue 2): Debian's wrk on loopback, keep-alive, 2 threads, 50 connections,
# against /healthz and a small JSON route (GET of a 200-byte JSON artifact from the
# orchestrator's store: id check, SQLite lookup, file read). Prints requests/s and p99 latency.
#   tests/bench/http_wrk.sh [BUILD_DIR] [DURATION_S]
set -euo pipefail
# shellcheck source=deploy/lib/common.sh
. "$(dirname "${BASH_SOURCE[0]}")/../../deploy/lib/common.sh"  # listening_port, machine_summary
build=${1:-build}
duration=${2:-10}
command -v wrk >/dev/null || { echo "wrk missing: run deploy/install-deps.sh" >&2; exit 1; }
bin="$build/services/orchestrator/seampath-orchestrator"
[ -x "$bin" ] || { echo "no $bin: build first" >&2; exit 1; }

run_dir=$(mktemp -d)
pid=
cleanup() { [ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null && wait "$pid" 2>/dev/null; rm -rf "$run_dir"; }
trap cleanup EXIT

start() {  # start <access-log true|false>
  "$bin" --port 0 --data-dir "$run_dir/data" --access-log "$1" >"$run_dir/out" 2>"$run_dir/err" &
  pid=$!
  port=
  for _ in $(seq 100); do port=$(listening_port "$run_dir/out") && break; sleep 0.05; done
  [ -n "$port" ] || { cat "$run_dir/err" >&2; exit 1; }
}
stop() { kill -TERM "$pid"; wait "$pid" || true; pid=; }

measure() {  # measure <label> <url>
  local out rps p99
  out=$(wrk -t2 -c50 -d"${duration}s" --latency "$2")
  rps=$(awk '/^Requests\/sec:/ {print $2}' <<<"$out")
  p99=$(awk '$1 == "99%" {print $2}' <<<"$out")
  printf '%-44s %12s %10s\n' "$1" "$rps" "$p99"
}

echo "machine: $(machine_summary)"
printf '%-44s %12s %10s\n' "route (wrk -t2 -c50 -d${duration}s)" "requests/s" "p99"
for log in false true; do
  start "$log"
  body='{"kind":"bench","points":[[0,0,0],[1,2,3]],"note":"small JSON artifact for the wrk benchmark......"}'
  id=$(curl -fsS -X POST -H 'Content-Type: application/json' --data-binary "$body" \
        "http://127.0.0.1:$port/v1/artifacts" | sed -n 's/.*"id":"\(sha256:[0-9a-f]*\)".*/\1/p')
  measure "GET /healthz (access log $log)" "http://127.0.0.1:$port/healthz"
  measure "GET /v1/artifacts/{id} JSON (access log $log)" "http://127.0.0.1:$port/v1/artifacts/$id"
  stop
done
