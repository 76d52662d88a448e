#!/usr/bin/env bash
# The Slurm pipeline without Slurm: N shards of render_array.sbatch as concurrent local
# processes (SLURM_ARRAY_* set as Slurm would), then verify.sbatch on the merged manifest.
#
#   FLYTHROUGH=build/app/flythrough scripts/slurm/run_local.sh N SHOT.json OUT [render options...]
#
# Exit code: the first failing shard's, else verify's.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: run_local.sh N SHOT OUT [render options...]" >&2
  exit 2
fi
n=$1
shot=$2
out=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
pids=()
for ((i = 0; i < n; i++)); do
  SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=$n SLURM_CPUS_PER_TASK=1 \
    bash "$here/render_array.sbatch" "$shot" "$out" "$@" &
  pids+=($!)
done
status=0
for pid in "${pids[@]}"; do
  rc=0
  wait "$pid" || rc=$?
  if [ $rc -ne 0 ] && [ $status -eq 0 ]; then status=$rc; fi
done
if [ $status -ne 0 ]; then
  echo "run_local.sh: a shard failed (exit code $status)" >&2
  exit $status
fi
SLURM_CPUS_PER_TASK=0 bash "$here/verify.sbatch" "$out/manifest.json"
