#!/usr/bin/env bash
# Installs missing packages (scripts/setup.sh), then configures and builds flythrough
# (Release) in build/. Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j "$(nproc)"
