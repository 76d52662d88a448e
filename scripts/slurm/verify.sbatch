#!/usr/bin/env bash
# After the array job: checks the merged manifest. By default every frame file is re-read and
# its checksum compared with OUT/manifest.json (mismatches are re-rendered to measure them);
# VERIFY_RENDER=1 renders every frame again instead. Exit code 1 on any mismatch or missing frame.
#
#   sbatch --dependency=afterany:JOBID scripts/slurm/verify.sbatch OUT/manifest.json
#SBATCH --job-name=flythrough-verify
#SBATCH --cpus-per-task=8
#SBATCH --output=flythrough-verify-%j.log
set -euo pipefail
if [ $# -ne 1 ]; then
  echo "usage: verify.sbatch OUT/manifest.json" >&2
  exit 2
fi
mode=(--files)
if [ "${VERIFY_RENDER:-0}" = 1 ]; then mode=(); fi
exec "${FLYTHROUGH:-flythrough}" verify "${mode[@]}" --threads "${SLURM_CPUS_PER_TASK:-0}" "$1"
