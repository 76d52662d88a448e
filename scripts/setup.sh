#!/usr/bin/env bash
# Installs every Debian package that flythrough's build, tests and demo need.
# Idempotent: when everything is present it only checks (no apt-get at all) and exits.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libimath-dev
  libtinygltf-dev libstb-dev nlohmann-json3-dev libglm-dev libtbb-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev fonts-dejavu-core libssl-dev
  libdraco-dev libmeshoptimizer-dev libsleef-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "flythrough setup: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
