#!/usr/bin/env bash
# Installs every Debian (bookworm) package that the build, the tests, the benchmarks and the
# demo need. Idempotent: packages already present are skipped by apt-get. Runs as root; as
# another user it re-runs itself through sudo when that is available.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git ca-certificates curl jq
  # libraries of DESIGN.md section 7
  libeigen3-dev libpcl-dev libopencv-dev libassimp-dev
  libboost-dev libboost-system-dev libboost-program-options-dev
  nlohmann-json3-dev libembree-dev libnanoflann-dev libvalijson-dev liblzf-dev
  libsqlite3-dev libspdlog-dev libfmt-dev libexpected-dev libssl-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev wrk docker-compose
  libxml2-dev  # XSD validation of the export XML (tests/unit/export)
  # peers compared side by side in tests/bench (never linked into the services)
  libopen3d-dev
  # the web HMI's browser tests (tests/e2e/hmi): Debian's Chromium, driven headless
  chromium
)
# Node.js and npm bundle the web HMI (services/hmi). Debian's, unless a Node.js with npm is
# there already: NodeSource's nodejs (which carries npm) conflicts with Debian's npm package.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  PACKAGES+=(nodejs npm)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: run as root (missing: ${missing[*]})" >&2; exit 1; }
  SUDO="sudo"
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
