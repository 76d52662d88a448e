#!/usr/bin/env bash
# Quick start 2: set up, build, and run the whole test suite (CTest; every GoogleTest case is
# its own CTest test). Warnings are errors (as in every build through scripts/build.sh). Extra arguments go to ctest (e.g. -R Cli).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DFLYTHROUGH_BUILD_TESTS=ON -DFLYTHROUGH_BUILD_BENCH=ON
cd build
ctest --output-on-failure -j "$(nproc)" "$@"
