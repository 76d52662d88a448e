#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, AddressSanitizer + UBSan) in build-fuzz/ and runs each for
# SECONDS (default 60) on a corpus seeded from scenes/examples, ../shared/gltf and a freshly
# rendered manifest. Exit 1 when any target finds a crash, a sanitiser report, a timeout (10 s
# per input) or runaway memory (2 GB); the input that did it is in build-fuzz/findings/TARGET/
# (add it to tests/bad_inputs/catalogue.json once fixed).
#   scripts/fuzz.sh [SECONDS] [TARGET ...]     targets: shot gltf lattice manifest (default: all)
# Targets run side by side, one per core (each single-threaded for SECONDS).
# Long runs: scripts/fuzz.sh 3600 gltf (the corpus in build-fuzz/corpus/ grows between runs).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(shot gltf lattice manifest)

bash scripts/setup.sh
if ! command -v clang++ >/dev/null; then
  echo "flythrough fuzz: clang++ is missing (the set-up installs Debian's clang); cannot build the fuzzers" >&2
  exit 1
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLYTHROUGH_WERROR=ON -DFLYTHROUGH_FUZZ=ON \
  -DFLYTHROUGH_BUILD_TESTS=ON -DFLYTHROUGH_BUILD_BENCH=OFF >/dev/null  # as scripts/sanitize.sh: one configuration
cmake --build build-fuzz -j "$(nproc)" --target fuzzers
render=build/app/flythrough  # the test build's, where there is one (the seed manifest only)
if [ ! -x "$render" ]; then
  cmake --build build-fuzz -j "$(nproc)" --target flythrough
  render=build-fuzz/app/flythrough
fi

# Seeds: every example shot (deform blocks included), the sample models under 1 MB, the
# example lattice, and the manifest of a two-frame render.
seed() {
  local target=$1 dir=build-fuzz/corpus/$1
  mkdir -p "$dir"
  case $target in
    shot) cp scenes/examples/*.json "$dir"/ ;;
    gltf) find ../shared/gltf \( -name '*.gltf' -o -name '*.glb' \) -size -1M -exec cp {} "$dir"/ \; ;;
    lattice) cp scenes/examples/morph/*.json "$dir"/ ;;
    manifest)
      "$render" render --frames 0-1 --resolution 8x8 --integrator preview --out build-fuzz/seed-render -q --overwrite
      cp build-fuzz/seed-render/manifest.json "$dir"/ ;;
  esac
}

# Each target runs single-threaded for SECONDS; as many run side by side as there are cores.
fuzz_one() {
  local t=$1
  ASAN_OPTIONS=detect_leaks=0 "build-fuzz/fuzz/fuzz_$t" "build-fuzz/corpus/$t" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="build-fuzz/findings/$t/" \
    >"build-fuzz/fuzz_$t.log" 2>&1
}
for t in "${targets[@]}"; do
  seed "$t"
  mkdir -p "build-fuzz/findings/$t"
done
jobs_max=$(nproc)
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n || true; done
  echo "flythrough fuzz: $t for ${seconds} s" >&2
  rm -f "build-fuzz/fuzz_$t.rc"
  { if fuzz_one "$t"; then echo 0; else echo 1; fi >"build-fuzz/fuzz_$t.rc"; } &
done
wait
failed=()
for t in "${targets[@]}"; do
  if [ "$(cat "build-fuzz/fuzz_$t.rc" 2>/dev/null)" != 0 ]; then
    failed+=("$t")
    tail -40 "build-fuzz/fuzz_$t.log" >&2
  else
    echo -n "$t: " >&2
    grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' "build-fuzz/fuzz_$t.log" | tr '\n' ' ' >&2
    echo >&2
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "flythrough fuzz: findings in ${failed[*]} (inputs in build-fuzz/findings/)" >&2
  exit 1
fi
echo "flythrough fuzz: ${targets[*]}: no findings in ${seconds} s each" >&2
