#!/usr/bin/env bash
# Static checks of the container deployment; needs docker-compose but no Docker engine.
#   tests/e2e/compose_config_test.sh [REPO_ROOT]    (default: two directories above this script)
# Exit 0: all checks pass. Exit 1: a check failed. Exit 77: docker-compose is not installed
# (register with CTest property SKIP_RETURN_CODE 77 to report that as skipped).
set -euo pipefail

repo="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
compose_file="$repo/deploy/docker-compose.yml"
dockerfile="$repo/docker/Dockerfile"
expected_services="cad export orchestrator registration scan"

# pass, fail (from this checkout, whichever REPO_ROOT is checked)
# shellcheck source=deploy/lib/common.sh
. "$(dirname "${BASH_SOURCE[0]}")/../../deploy/lib/common.sh"

for f in "$compose_file" "$dockerfile"; do
  [ -f "$f" ] || { echo "FAIL: missing $f" >&2; exit 1; }
done
if ! command -v docker-compose >/dev/null 2>&1; then
  echo "SKIP: docker-compose not found on PATH (apt-get install docker-compose)" >&2
  exit 77
fi

# 1. The compose file parses and validates against its schema.
if out="$(docker-compose -f "$compose_file" config -q 2>&1)"; then
  pass "docker-compose config -q accepts $compose_file"
else
  fail "docker-compose config -q rejects $compose_file:"$'\n'"$out"
fi

# 2. Exactly the five services of DESIGN.md §5.
if services="$(docker-compose -f "$compose_file" config --services 2>&1)"; then
  actual="$(echo "$services" | sed '/^[[:space:]]*$/d' | sort | tr '\n' ' ' | sed 's/ $//')"
  if [ "$actual" = "$expected_services" ]; then
    pass "services are exactly: $actual"
  else
    fail "services are '$actual', expected '$expected_services'"
  fi
else
  fail "docker-compose config --services failed:"$'\n'"$services"
fi

# 3. Dockerfile: multi-stage, with a stage named build, and the final stage not that one (the
#    toolchain stays out of the image).
from_count="$(grep -Eic '^[[:space:]]*FROM[[:space:]]' "$dockerfile" || true)"
last_from="$(grep -Ei '^[[:space:]]*FROM[[:space:]]' "$dockerfile" | tail -n 1)"
if [ "$from_count" -ge 2 ] && grep -Eiq '^[[:space:]]*FROM[[:space:]].*[[:space:]]AS[[:space:]]+build[[:space:]]*$' "$dockerfile" &&
   ! grep -Eiq '[[:space:]]AS[[:space:]]+build[[:space:]]*$' <<<"$last_from"; then
  pass "Dockerfile has $from_count FROM stages, a build stage, and a final stage apart from it"
else
  fail "Dockerfile has $from_count FROM stages (last: $last_from); expected a build stage and a final stage apart from it"
fi

# 4. Dockerfile: the final stage switches to a user other than root.
last_from="$(grep -Ein '^[[:space:]]*FROM[[:space:]]' "$dockerfile" | tail -n1 | cut -d: -f1)"
user_line="$(grep -Ein '^[[:space:]]*USER[[:space:]]' "$dockerfile" | tail -n1 || true)"
if [ -z "$user_line" ]; then
  fail "Dockerfile has no USER line (the container would run as root)"
else
  user_lineno="${user_line%%:*}"
  user="$(echo "${user_line#*:}" | awk '{print $2}')"
  user_name="${user%%:*}"
  if [ "$user_lineno" -lt "${last_from:-0}" ]; then
    fail "the last USER line ($user) is not in the final stage"
  elif [ "$user_name" = "root" ] || [ "$user_name" = "0" ]; then
    fail "Dockerfile USER is root ($user)"
  else
    pass "Dockerfile final stage runs as USER $user"
  fi
fi

# 5. Each service runs its own binary on its port and has a health check on that port
#    (resolved config, so anchors and merges are already applied; PyYAML ships with
#    docker-compose 1.x).
if command -v python3 >/dev/null 2>&1 && python3 -c 'import yaml' 2>/dev/null; then
  if out="$(docker-compose -f "$compose_file" config 2>/dev/null | python3 -c '
import sys, yaml
ports = {"orchestrator": 8080, "cad": 8081, "scan": 8082, "registration": 8083, "export": 8084}
svcs = (yaml.safe_load(sys.stdin) or {}).get("services", {})
bad = []
for name, port in ports.items():
    s = svcs.get(name, {})
    cmd = s.get("command") or []
    cmd = cmd.split() if isinstance(cmd, str) else [str(c) for c in cmd]
    if not cmd or cmd[0] != "seampath-" + name:
        bad.append("%s: command does not start with seampath-%s: %r" % (name, name, cmd))
    for flag, want in (("--bind", "0.0.0.0"), ("--port", str(port))):
        if flag not in cmd or cmd.index(flag) + 1 >= len(cmd) or cmd[cmd.index(flag) + 1] != want:
            bad.append("%s: expected %s %s in %r" % (name, flag, want, cmd))
    test = " ".join(str(t) for t in (s.get("healthcheck") or {}).get("test") or [])
    if "http://127.0.0.1:%d/healthz" % port not in test:
        bad.append("%s: healthcheck does not probe port %d /healthz: %r" % (name, port, test))
print("\n".join(bad))
sys.exit(1 if bad else 0)
')"; then
    pass "each service runs seampath-<name> --bind 0.0.0.0 --port <its port> with a /healthz check"
  else
    fail "service commands / health checks:"$'\n'"$out"
  fi
else
  echo "NOTE: python3 with PyYAML not found; skipped the per-service command/healthcheck check"
fi

if [ "$failures" -ne 0 ]; then
  echo "compose_config_test: $failures check(s) failed" >&2
  exit 1
fi
echo "compose_config_test: all checks passed"
