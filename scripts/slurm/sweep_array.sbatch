#!/usr/bin/env bash
# One task of a gearsim sweep's job array: runs shard $SLURM_ARRAY_TASK_ID of $GEARSIM_TASKS into
# $GEARSIM_OUT/shard-<task>. Submitted by submit.sh, which sets the GEARSIM_* variables.
# Rerunning a task (or the whole array) skips the points it already finished.
#SBATCH --job-name=gearsim-sweep
#SBATCH --cpus-per-task=1
# The task succeeds when its shard ran to the end: points that failed a spec (exit 1), diverged
# (3) or whose scenario was refused (2, with a summary written) are results the merge joins;
# unfinished points (5), a refused command (2, nothing written) or a bug (4) fail the task, and
# the merge, which depends on every task (afterok), waits for a rerun.
set -uo pipefail
shard="$GEARSIM_OUT/shard-$SLURM_ARRAY_TASK_ID"
"${GEARSIM:-gearsim}" batch "$GEARSIM_SWEEP" \
  --shard "$SLURM_ARRAY_TASK_ID/$GEARSIM_TASKS" \
  -j "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$shard"
code=$?
case "$code" in
  0 | 1 | 3) exit 0 ;;
  2) [[ -f "$shard/summary.csv" ]] && exit 0 ;;
esac
exit "$code"
