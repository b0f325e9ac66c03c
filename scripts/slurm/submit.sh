#!/usr/bin/env bash
# Runs a sweep across a Slurm job array and merges the shards at the end.
#   scripts/slurm/submit.sh SWEEP OUT TASKS [sbatch options...]
# e.g. scripts/slurm/submit.sh scenes/backlash_grid.sweep.yaml /shared/out/grid 16 --cpus-per-task=4
# Task K runs `gearsim batch SWEEP --shard K/TASKS` into OUT/shard-K; a job that depends on the
# whole array (afterok) runs `gearsim merge` into OUT/merged. OUT must be on a filesystem every
# node sees. Set GEARSIM to the binary's path if it is not on PATH. Prints the two job ids.
set -euo pipefail
sweep=$(realpath "${1:?usage: submit.sh SWEEP OUT TASKS [sbatch options...]}")
out=$(realpath -m "${2:?usage: submit.sh SWEEP OUT TASKS [sbatch options...]}")
tasks=${3:?usage: submit.sh SWEEP OUT TASKS [sbatch options...]}
shift 3
here=$(dirname "$(realpath "$0")")
mkdir -p "$out/logs"
export GEARSIM_SWEEP="$sweep" GEARSIM_OUT="$out" GEARSIM_TASKS="$tasks"
array=$(sbatch --parsable --array="1-$tasks" --output="$out/logs/%A_%a.out" --export=ALL "$@" \
  "$here/sweep_array.sbatch")
merge=$(sbatch --parsable --dependency="afterok:${array%%;*}" --output="$out/logs/merge.out" \
  --export=ALL "$here/merge.sbatch")
echo "$array $merge"
