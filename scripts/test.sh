#!/usr/bin/env bash
# Quick start, command 2: set everything up and run the whole test suite through CTest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh
ctest --test-dir "${ZOMEFAB_BUILD_DIR:-build}" --output-on-failure -j "$(nproc)"
