#!/usr/bin/env bash
# Joins the shards of a job array into $GEARSIM_OUT/merged once every task has finished
# (submit.sh makes it depend on the array with afterok).
#SBATCH --job-name=gearsim-merge
set -euo pipefail
shards=()
for task in $(seq 1 "$GEARSIM_TASKS"); do shards+=("$GEARSIM_OUT/shard-$task"); done
exec "${GEARSIM:-gearsim}" merge "${shards[@]}" --out "$GEARSIM_OUT/merged"
