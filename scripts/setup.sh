#!/usr/bin/env bash
# Installs every Debian 12 package ZomeFab needs and builds it in Release into build/.
# Idempotent: packages already present are not fetched again, and the build is incremental.
# Runs as root (or with sudo available) on a fresh Debian 12 machine.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

packages=(
  build-essential cmake ninja-build pkg-config ccache
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libopenvdb-dev libtbb-dev libblosc-dev zlib1g-dev libboost-iostreams-dev
  libmaxflow-dev libeigen3-dev libzip-dev lib3mf-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev libpugixml-dev
  libgtest-dev libgmock-dev libbenchmark-dev libgoogle-perftools-dev libxxhash-dev
  prusa-slicer
  chromium libjs-three
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The browser test drives chromium with puppeteer-core (npm, pinned in tests/browser/package.json).
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends nodejs npm
fi
if [ ! -d tests/browser/node_modules/puppeteer-core ]; then
  (cd tests/browser && PUPPETEER_SKIP_DOWNLOAD=1 npm install --no-audit --no-fund --silent)
fi

build_dir="${ZOMEFAB_BUILD_DIR:-build}"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
# Two cores and CGAL-heavy translation units: one job per core keeps memory and time in check.
cmake --build "$build_dir" -j "$(nproc)"
