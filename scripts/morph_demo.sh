#!/usr/bin/env bash
# Image morphing example: makes two synthetic 192x108 EXR images with oiiotool (an orange "A"
# square on blue checks, a green "B" square on brown checks), then morphs A into B with the
# lattice scenes/examples/morph/boxes_lattice.json: out/morph_demo/morph.0000-0005.exr and
# contact_sheet.png. Builds flythrough first if build/app/flythrough is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x build/app/flythrough ]; then
  bash scripts/build.sh -DFLYTHROUGH_BUILD_TESTS=OFF -DFLYTHROUGH_BUILD_BENCH=OFF
fi
out=out/morph_demo
mkdir -p "$out"
font=/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf
oiiotool --pattern checker:color1=0.08,0.1,0.2:color2=0.16,0.2,0.4:width=12:height=12 192x108 3 \
  --box:color=0.9,0.25,0.1:fill=1 40,30,88,78 --text:x=54:y=66:size=28:color=1,1,1:font=$font "A" \
  --ch R,G,B,A=1.0 -d half -o "$out/a.exr"
oiiotool --pattern checker:color1=0.2,0.12,0.05:color2=0.4,0.25,0.1:width=12:height=12 192x108 3 \
  --box:color=0.15,0.8,0.3:fill=1 104,22,152,70 --text:x=118:y=58:size=28:color=1,1,1:font=$font "B" \
  --ch R,G,B,A=1.0 -d half -o "$out/b.exr"
./build/app/flythrough morph "$out/a.exr" "$out/b.exr" --lattice scenes/examples/morph/boxes_lattice.json \
  --frames 6 --out "$out" "$@"
echo "Frames: $(pwd)/$out/morph.####.exr   Contact sheet: $(pwd)/$out/contact_sheet.png"
