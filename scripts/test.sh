#!/usr/bin/env bash
# Quick start 2: set up, build, and run the whole test suite (CTest; every GoogleTest case is
# its own CTest test). Warnings are errors (as in every build through scripts/build.sh). Then,
# as hostile-input checks: the unit tests and the bad-input catalogue under AddressSanitizer +
# UBSan (scripts/sanitize.sh) and 60 s of fuzzing per parser (scripts/fuzz.sh). Extra arguments
# go to the main ctest run (e.g. -R Cli) and skip the sanitiser and fuzzing stages.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DFLYTHROUGH_BUILD_TESTS=ON -DFLYTHROUGH_BUILD_BENCH=ON
(cd build && ctest --output-on-failure -j "$(nproc)" "$@")
if [ $# -eq 0 ]; then
  bash scripts/sanitize.sh
  bash scripts/fuzz.sh 60
fi
