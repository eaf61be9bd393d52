#!/usr/bin/env bash
# Installs exactly the Debian 12 packages SpatialCoT needs to build and test.
# A no-op when everything is present. Needs root (or sudo) only when something is missing.
#   scripts/install-deps.sh            build + test dependencies
#   scripts/install-deps.sh --bench    also the Python packages used by the comparison benchmarks
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config binutils ccache
  libeigen3-dev
  libpcl-dev
  libcgal-dev libgmp-dev libmpfr-dev
  libompl-dev
  libceres-dev
  coinor-libipopt-dev
  nlohmann-json3-dev
  libcli11-dev
  libcpp-httplib-dev
  libstb-dev
  libcairo2-dev zlib1g-dev
  libembree-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  # The studio's browser tests (tests/studio): Debian's Chromium, driven by Playwright from npm.
  chromium
)
# Node.js and npm for the browser tests: Debian's packages unless the machine already has both
# (a newer Node.js installed otherwise is kept).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi
if [[ "${1:-}" == "--bench" ]]; then
  PACKAGES+=(python3-scipy python3-numpy python3-open3d)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present."
  exit 0
fi

echo "install-deps: missing ${#missing[@]} package(s): ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
  else
    echo "install-deps: not root and no sudo; install them as root:" >&2
    echo "  apt-get install --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done."
