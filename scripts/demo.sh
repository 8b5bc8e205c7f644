#!/usr/bin/env bash
# Quick start, command 1: set everything up and run the main job on the bundled model.
# Results go to out/spot/ (see docs/outputs.md for every file written there).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh
./build/zomefab build data/spot.obj --height 400 --printer ultimaker3 -o out/spot --force
./build/zomefab validate out/spot
