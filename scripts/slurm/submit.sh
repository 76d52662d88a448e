#!/usr/bin/env bash
# Queues a shot as a Slurm array of N shard tasks, then its verification once all have ended.
#
#   scripts/slurm/submit.sh N SHOT.json OUT [render options...]
#   FLYTHROUGH=/path/to/flythrough SBATCH_OPTIONS="--partition=render --account=vfx" \
#     scripts/slurm/submit.sh 16 shot.json /shared/out --spp 64
#
# OUT must be on a file system every node sees (the shards share OUT/manifest.json through
# flock(2); on NFS use a version with working locks, NFSv4 or lockd). SBATCH_OPTIONS (split at
# spaces) go to both sbatch calls and override the scripts' #SBATCH lines (partition, account,
# --cpus-per-task, --time, ...). The verification job depends on the array with afterany, so it
# also runs when tasks failed or were cancelled: it then reports their frames as MISSING and
# ends FAILED. Running the same command again resumes: shards skip their complete frames.
# Prints the job ids and how to watch and cancel them; the last line is for scripts:
#   jobs RENDER_JOB_ID VERIFY_JOB_ID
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
read -r -a extra <<<"${SBATCH_OPTIONS:-}"
mkdir -p "$out"
job=$(sbatch --parsable "${extra[@]}" --array="0-$((n - 1))" --export=ALL --output="$out/slurm-render-%A_%a.log" \
  "$here/render_array.sbatch" "$shot" "$out" "$@")
job=${job%%;*}
verify=$(sbatch --parsable "${extra[@]}" --dependency="afterany:$job" --export=ALL --output="$out/slurm-verify-%j.log" \
  "$here/verify.sbatch" "$out/manifest.json")
verify=${verify%%;*}
echo "render array job $job ($n tasks), verification job $verify"
echo "  watch:   squeue -j $job,$verify   (afterwards: scontrol show job $verify; sacct -j $job,$verify where accounting runs)"
echo "  logs:    $out/slurm-render-${job}_*.log, $out/slurm-verify-$verify.log"
echo "  cancel:  scancel $job $verify   (one task: scancel ${job}_K)"
echo "  resume:  run the same submit.sh command again"
echo "jobs $job $verify"
