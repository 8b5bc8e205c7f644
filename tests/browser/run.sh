#!/usr/bin/env bash
# CTest's browser test: build the bundled model small (250 mm, estimates on), then open its
# report.html in headless chromium (report_test.js). The screenshot is kept beside the build.
# Usage: tests/browser/run.sh ZOMEFAB_BINARY WORK_DIR
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="$1"; work="$2"
[ -d "$here/node_modules/puppeteer-core" ] || { echo "puppeteer-core is not installed: run scripts/setup.sh (npm install in tests/browser)"; exit 1; }
rm -rf "$work"; mkdir -p "$work"
"$bin" build "$here/../../data/spot.obj" --height 250 --printer ultimaker3 -q -o "$work/spot"
node "$here/report_test.js" "$work/spot/report.html" "$work/report-view.png"
