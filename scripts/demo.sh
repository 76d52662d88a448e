#!/usr/bin/env bash
# Quick start 1: set up, build, and render the built-in default fly-through to out/default/
# (96 EXR frames and contact_sheet.png). Extra arguments go to `flythrough render`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DFLYTHROUGH_BUILD_TESTS=OFF -DFLYTHROUGH_BUILD_BENCH=OFF
./build/app/flythrough render --out out/default "$@"
echo "Frames: $(pwd)/out/default/frame.####.exr   Contact sheet: $(pwd)/out/default/contact_sheet.png"
