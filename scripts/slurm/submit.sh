#!/usr/bin/env bash
# Queues a shot as a Slurm array of N shard tasks, then its verification once all succeed.
#
#   scripts/slurm/submit.sh N SHOT.json OUT [render options...]
#   FLYTHROUGH=/path/to/flythrough scripts/slurm/submit.sh 16 shot.json /shared/out --spp 64
#
# OUT must be on a file system every node sees (the shards share OUT/manifest.json through
# flock(2); on NFS use a version with working locks, NFSv4 or lockd).
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: submit.sh N SHOT OUT [render options...]" >&2
  exit 2
fi
n=$1
shot=$2
out=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
job=$(sbatch --parsable --array="0-$((n - 1))" --export=ALL "$here/render_array.sbatch" "$shot" "$out" "$@")
job=${job%%;*}
verify=$(sbatch --parsable --dependency="afterok:$job" --export=ALL "$here/verify.sbatch" "$out/manifest.json")
echo "render array job $job ($n tasks), verification job ${verify%%;*}"
