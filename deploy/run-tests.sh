#!/usr/bin/env bash
# The README's test command: installs the dependencies, configures and builds everything with
# tests (Release, into build/), then runs the unit, contract and end-to-end tests.
#
#   deploy/run-tests.sh
#
# Exits non-zero if the build fails, a test fails, or no test matches the labels.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"

step() { printf '\n==> %s\n' "$*"; }

step "installing dependencies (deploy/install-deps.sh)"
deploy/install-deps.sh

step "configuring and building (Release, tests on, into build/)"
build_start=$SECONDS
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSEAMPATH_BUILD_TESTS=ON
cmake --build build
echo "build time: $((SECONDS - build_start)) s"

step "running the tests (labels unit, contract, e2e)"
test_start=$SECONDS
status=0
ctest --test-dir build -L 'unit|contract|e2e' --output-on-failure --no-tests=error -j2 || status=$?
echo "test time: $((SECONDS - test_start)) s"
if ((status != 0)); then
  echo "run-tests.sh: FAILED (ctest exit $status)" >&2
  exit "$status"
fi
echo "run-tests.sh: all tests passed"
