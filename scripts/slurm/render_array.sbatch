#!/usr/bin/env bash
# One shard of a shot per Slurm array task; every task writes into the same output directory
# (a shared file system) and merges its frames into OUT/manifest.json.
#
#   sbatch --array=0-7 scripts/slurm/render_array.sbatch SHOT.json OUT [render options...]
#   (or scripts/slurm/submit.sh, which also queues the verification)
#
# Task k of the array renders --shard (k - min)/count, where count = SLURM_ARRAY_TASK_COUNT:
# frame i of the range goes to shard i mod count. --resume makes a requeued or re-submitted
# task skip its frames that are already complete. Runs unchanged outside Slurm when the
# SLURM_ARRAY_* variables are set by hand (scripts/slurm/run_local.sh does that).
# FLYTHROUGH names the binary (default: flythrough on PATH).
#SBATCH --job-name=flythrough-render
#SBATCH --cpus-per-task=8
#SBATCH --output=flythrough-render-%A_%a.log
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: render_array.sbatch SHOT OUT [render options...]" >&2
  exit 2
fi
shot=$1
out=$2
shift 2
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-(N-1)}"
: "${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT is not set}"
index=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
exec "${FLYTHROUGH:-flythrough}" render "$shot" --out "$out" \
  --shard "$index/$SLURM_ARRAY_TASK_COUNT" --threads "${SLURM_CPUS_PER_TASK:-0}" --resume --quiet \
  --log-json "$out/render-shard-$index.jsonl" "$@"
