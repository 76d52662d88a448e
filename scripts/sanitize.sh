#!/usr/bin/env bash
# Builds the unit tests of every module, the command line and the bad-input catalogue with
# AddressSanitizer + UBSan (clang, in build-fuzz/, shared with scripts/fuzz.sh) and runs them:
# animation_tests, renderer_tests, report_tests, scenes_tests, app_core_tests and app_tests'
# catalogue cases.
# Any sanitiser report fails its test (UBSan does not recover). Extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if ! command -v clang++ >/dev/null; then
  echo "flythrough sanitize: clang++ is missing (the set-up installs Debian's clang)" >&2
  exit 1
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLYTHROUGH_WERROR=ON -DFLYTHROUGH_FUZZ=ON \
  -DFLYTHROUGH_BUILD_TESTS=ON -DFLYTHROUGH_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target animation_tests renderer_tests report_tests scenes_tests app_core_tests app_tests flythrough libm_probe
cd build-fuzz
export ASAN_OPTIONS=detect_leaks=0
ctest --output-on-failure -j "$(nproc)" -L '^(animation_tests|renderer_tests|report_tests|scenes_tests|app_core_tests)$' "$@"
ctest --output-on-failure -j "$(nproc)" -R '^(Catalogue/BadInput|BadInputCatalogue)\.' "$@"
