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
  slurm-wlm munge
  clang libclang-rt-14-dev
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
# Packages with daemons (munge, slurm-wlm) must not start them system-wide: the Slurm test
# starts its own cluster (scripts/slurm/local_cluster.sh). Debian's policy-rc.d says so for the
# duration of the install, where none is in place already.
policy=/usr/sbin/policy-rc.d
if [ ! -e "$policy" ]; then
  printf '#!/bin/sh\nexit 101\n' | "${sudo_cmd[@]}" tee "$policy" >/dev/null
  "${sudo_cmd[@]}" chmod +x "$policy"
  trap '"${sudo_cmd[@]}" rm -f "$policy"' EXIT
fi
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
