#!/usr/bin/env bash
# End to end against real Slurm daemons (scripts/slurm/local_cluster.sh): submit.sh renders a
# shot as a 4-task array on a one-node cluster bound to 127.0.0.1, the dependent verify job
# checks it; then a cancelled task shows up as MISSING frames in the verify job's report and
# FAILED state, and submitting again resumes to frames identical to an uninterrupted render.
#
#   tests/slurm/slurm_cluster_test.sh FLYTHROUGH_BINARY SOURCE_DIR
#
# Exit 0 pass, 1 fail, 77 skipped (the daemons cannot start here: the reason is printed).
set -euo pipefail
flythrough=$1
src=$2
cluster=$src/scripts/slurm/local_cluster.sh
work=$(mktemp -d /tmp/flythrough-slurm-test-XXXXXX)
state=$work/cluster
cleanup() {
  "$cluster" stop "$state" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$work"/out*/slurm-*.log "$state"/log/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }; done
  exit 1
}

rc=0
"$cluster" start "$state" >"$work/start.log" 2>&1 || rc=$?
if [ $rc -ne 0 ]; then
  echo "SKIP: the one-node Slurm cluster cannot start here (local_cluster.sh exit $rc):" >&2
  cat "$work/start.log" >&2
  exit 77
fi
export SLURM_CONF=$state/slurm.conf FLYTHROUGH=$flythrough SBATCH_OPTIONS="--cpus-per-task=1"

# 12 frames of the city at 64x36 (quick), and a slower variant to cancel a task of mid-run.
shot() {  # shot NAME RESOLUTION SPP
  cat >"$work/$1.json" <<EOF
{"scene": {"builtin": "city"},
 "camera": {"path": {"type": "catmull-rom", "points": [[30, 12, 30], [0, 6, 36], [-30, 12, 30]]},
            "timing": {"duration": 0.5}, "look": {"mode": "focus", "target": [0, 4, 0]}},
 "output": {"dir": "unused", "fps": 24, "resolution": $2, "spp": $3}}
EOF
}
shot quick "[64, 36]" 1
shot slow "[480, 270]" 16

jobs_of() { sed -n 's/^jobs \([0-9]*\) \([0-9]*\)$/\1 \2/p' "$1"; }
wait_for() {  # wait_for JOB...: until squeue lists none of them (at most 600 s)
  local ids
  ids=$(IFS=,; echo "$*")
  for _ in $(seq 1200); do
    [ -z "$(squeue -h -j "$ids" 2>/dev/null)" ] && return 0
    sleep 0.5
  done
  fail "jobs $ids still queued after 600 s"
}
state_of() { scontrol show job "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' ' | sed 's/ $//'; }

# 1-4: a clean run.
"$src/scripts/slurm/submit.sh" 4 "$work/quick.json" "$work/out" >"$work/submit1.txt" || fail "submit.sh: $(cat "$work/submit1.txt")"
read -r job verify <<<"$(jobs_of "$work/submit1.txt")"
[ -n "$job" ] && [ -n "$verify" ] || fail "submit.sh printed no job ids: $(cat "$work/submit1.txt")"
grep -q "scancel $job $verify" "$work/submit1.txt" || fail "submit.sh does not say how to cancel"
wait_for "$job" "$verify"
[ "$(state_of "$job")" = COMPLETED ] || fail "array job $job: $(state_of "$job")"
[ "$(state_of "$verify")" = COMPLETED ] || fail "verify job $verify: $(state_of "$verify")"
[ "$(scontrol show job "$job" | grep -c 'ArrayTaskId=')" = 4 ] || fail "expected 4 array tasks"
[ "$(ls "$work/out" | grep -c '^frame\.[0-9]*\.exr$')" = 12 ] || fail "expected 12 frames: $(ls "$work/out")"
grep -q "12 OK, 0 within tolerance, 0 mismatch, 0 missing" "$work/out/slurm-verify-$verify.log" || fail "verify log: $(cat "$work/out/slurm-verify-$verify.log")"
"$flythrough" verify --files -q "$work/out/manifest.json" >/dev/null || fail "verify --files"
[ "$(grep -c '"frame":' "$work/out/manifest.json")" = 12 ] || fail "manifest.json does not list 12 frames"
echo "clean run: array $job COMPLETED (4 tasks), verify $verify COMPLETED, 12 frames"

# 5: cancel a running task: its frames are MISSING, the verify job FAILED; submit again resumes.
"$src/scripts/slurm/submit.sh" 4 "$work/slow.json" "$work/out2" >"$work/submit2.txt" || fail "submit.sh (slow)"
read -r job2 verify2 <<<"$(jobs_of "$work/submit2.txt")"
# The task is cancelled once its flythrough has recorded its first frame (of 3) in its own
# journal: a kill sent while slurmstepd is still launching the batch script can miss the
# process under proctrack/linuxproc, which then renders on under a CANCELLED job.
cancelled=""
for _ in $(seq 1200); do
  for t in $(squeue -h -j "$job2" -t RUNNING -o %i 2>/dev/null); do
    journal=$work/out2/render-shard-${t##*_}.jsonl
    if grep -q '"status":"rendered"' "$journal" 2>/dev/null; then cancelled=$t; break 2; fi
  done
  sleep 0.1
done
[ -n "$cancelled" ] || fail "no task of $job2 recorded a frame"
scancel "$cancelled"
wait_for "$job2" "$verify2"
[ "$(state_of "$cancelled")" = CANCELLED ] || fail "task $cancelled: $(state_of "$cancelled")"
[ "$(state_of "$verify2")" = FAILED ] || fail "verify job $verify2 after a cancelled task: $(state_of "$verify2")"
grep -q "MISSING  planned but never recorded" "$work/out2/slurm-verify-$verify2.log" || fail "the verify report names no MISSING frame"
"$src/scripts/slurm/submit.sh" 4 "$work/slow.json" "$work/out2" >"$work/submit3.txt" || fail "submit.sh (resume)"
read -r job3 verify3 <<<"$(jobs_of "$work/submit3.txt")"
wait_for "$job3" "$verify3"
[ "$(state_of "$job3")" = COMPLETED ] && [ "$(state_of "$verify3")" = COMPLETED ] || fail "resubmission: $(state_of "$job3") / $(state_of "$verify3")"
grep -q '"status":"skipped"' "$work"/out2/render-shard-*.jsonl || fail "the resubmission rendered every frame again instead of resuming"
"$flythrough" render "$work/slow.json" --out "$work/reference" -q --no-contact-sheet >/dev/null || fail "reference render"
(cd "$work/out2" && "$flythrough" checksum frame.*.exr) >"$work/resumed.txt"
(cd "$work/reference" && "$flythrough" checksum frame.*.exr) >"$work/reference.txt"
cmp -s "$work/resumed.txt" "$work/reference.txt" || fail "resumed frames differ from an uninterrupted render: $(diff "$work/resumed.txt" "$work/reference.txt")"
echo "cancelled $cancelled: verify $verify2 FAILED with MISSING frames; resubmitted: $job3 and $verify3 COMPLETED, $(wc -l <"$work/resumed.txt") frames identical to an uninterrupted render"
"$cluster" stop "$state" >/dev/null
for p in "$state"/run/*.pid; do [ -e "$p" ] && fail "a PID file is left: $p"; done
echo PASS
