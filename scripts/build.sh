#!/usr/bin/env bash
# Installs missing packages (scripts/setup.sh), then configures and builds flythrough
# (Release, warnings as errors) in build/. Usage: scripts/build.sh [extra cmake -D options]
# demo.sh and test.sh both build through here with the same compile flags (they differ only in
# which targets exist), so the test command after the demo reuses the demo's objects.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DFLYTHROUGH_WERROR=ON "$@" >/dev/null
cmake --build build -j "$(nproc)"
