#!/usr/bin/env bash
# ctest SlurmJobArray: a one-node Slurm cluster (scripts/slurm/local_cluster.sh) runs a 6-point
# sweep as a 3-task job array plus the dependent merge job (scripts/slurm/submit.sh); the merged
# summary must equal an unsharded `gearsim batch` of the same sweep byte for byte.
#   job_array_test.sh GEARSIM SOURCE_DIR
# Exit 77 (ctest: skipped) when Slurm is not installed, unless GEARSIM_REQUIRE_SLURM=1.
set -euo pipefail
gearsim=$(realpath "$1")
source_dir=$(realpath "$2")
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "slurm-wlm / munge not installed"
  [[ "${GEARSIM_REQUIRE_SLURM:-0}" == 1 ]] && exit 1
  exit 77
fi
work=$(mktemp -d /tmp/gearsim_slurm.XXXXXX)
cluster="$work/cluster"
cleanup() {
  "$source_dir/scripts/slurm/local_cluster.sh" stop "$cluster" || true
  rm -rf "$work" || true  # a leftover temporary folder must not fail the test
}
trap cleanup EXIT
# A port of our own, so a second checkout's test (or a stale cluster) does not collide.
export GEARSIM_SLURM_PORT=$((20000 + ($$ % 10000) * 2))
export SLURM_CONF
SLURM_CONF=$("$source_dir/scripts/slurm/local_cluster.sh" start "$cluster")

cat > "$work/grid.sweep.yaml" <<SWEEP
name: slurm_test
base: $source_dir/scenes/servo_pid_backlash.yaml
axes:
  - {key: simulation.duration_s, values: [1.5]}
  - {key: plant.meshes.motor_load.backlash_deg, values: [0, 0.5, 1]}
  - {key: reference.amplitude_deg, values: [10, 50]}
SWEEP
export GEARSIM="$gearsim"
read -r array merge < <("$source_dir/scripts/slurm/submit.sh" "$work/grid.sweep.yaml" "$work/out" 3)
echo "array job $array, merge job $merge"
# Exit 1: some of the short runs miss the scene's settling spec (results written all the same).
direct=0
"$gearsim" batch "$work/grid.sweep.yaml" -j 2 --out "$work/direct" >/dev/null 2>&1 || direct=$?
[[ "$direct" == 0 || "$direct" == 1 ]] || { echo "FAIL: the unsharded batch exited $direct"; exit 1; }

# Wait for the merge job to leave the queue (no accounting here, so poll squeue).
for _ in $(seq 1 240); do
  squeue -h -j "$merge" 2>/dev/null | grep -q . || break
  sleep 0.5
done
if [[ ! -f "$work/out/merged/summary.csv" ]]; then
  echo "FAIL: no merged summary; logs:"
  tail -n +1 "$work/out/logs/"* "$cluster/log/slurmctld.log" | tail -n 60
  exit 1
fi
for task in 1 2 3; do
  [[ -f "$work/out/shard-$task/manifest.json" ]] || { echo "FAIL: shard $task did not run"; exit 1; }
done
if ! cmp "$work/out/merged/summary.csv" "$work/direct/summary.csv"; then
  diff "$work/out/merged/summary.csv" "$work/direct/summary.csv" || true
  echo "FAIL: merged summary differs from the unsharded batch"
  exit 1
fi
echo "PASS: 3 array tasks + merge = the unsharded summary ($(($(wc -l < "$work/direct/summary.csv") - 1)) points)"
