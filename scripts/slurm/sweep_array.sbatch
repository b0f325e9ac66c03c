#!/usr/bin/env bash
# One task of a gearsim sweep's job array: runs shard $SLURM_ARRAY_TASK_ID of $GEARSIM_TASKS into
# $GEARSIM_OUT/shard-<task>. Submitted by submit.sh, which sets the GEARSIM_* variables.
# Rerunning a task (or the whole array) skips the points it already finished.
#SBATCH --job-name=gearsim-sweep
#SBATCH --cpus-per-task=1
set -euo pipefail
exec "${GEARSIM:-gearsim}" batch "$GEARSIM_SWEEP" \
  --shard "$SLURM_ARRAY_TASK_ID/$GEARSIM_TASKS" \
  -j "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$GEARSIM_OUT/shard-$SLURM_ARRAY_TASK_ID"
