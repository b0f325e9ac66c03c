#!/usr/bin/env bash
# The step scheme's accuracy on the shipped scenes (docs/model.md, section 7a): servo_pid.yaml (the
# saturating 50 deg step and the disturbance) and servo_pid_backlash.yaml (1 deg of play, its
# impacts), 5 s, each scheme at dt = 1e-4 and 5e-5, against a leapfrog run at dt = 2.5e-6; the
# largest load-angle difference at the control instants. The exact solution of the linear loop
# is in build/bench/mujoco_bench --benchmark_filter=Accuracy instead.
#   bench/step_accuracy.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
root="$(cd "$(dirname "$0")/.." && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {  # $1 scene, $2 scheme, $3 dt -> the run's folder
  local out="$work/$(basename "$1" .yaml)_$2_$3"
  "$build/gearsim" run "$root/scenes/$1" --quiet --out "$out" --set "simulation.step_scheme=$2" \
    --set "simulation.physics_step_s=$3" --set simulation.max_physics_steps=1e7 > /dev/null
  echo "$out"
}
for scene in ${SCENES:-servo_pid.yaml servo_pid_backlash.yaml}; do
  reference=$(run "$scene" leapfrog 2.5e-6)
  for scheme in symplectic_euler leapfrog; do
    for dt in 1e-4 5e-5; do
      python3 - "$scene" "$scheme" "$dt" "$reference/timeseries.csv" "$(run "$scene" "$scheme" "$dt")/timeseries.csv" <<'PY'
import csv, math, sys
scene, scheme, dt, ref_path, run_path = sys.argv[1:]
def angles(path):
    rows = csv.reader(open(path))
    column = next(rows).index("load_gear.angle_rad")
    return [float(row[column]) for row in rows]
ref, run = angles(ref_path), angles(run_path)
assert len(ref) == len(run), "the runs' control instants differ"
worst = max(abs(a - b) for a, b in zip(ref, run))
print(f"{scene:24s} {scheme:17s} dt {dt:5s}  largest load-angle difference {math.degrees(worst):.3g} deg")
PY
    done
  done
done
