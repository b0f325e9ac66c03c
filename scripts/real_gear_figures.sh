#!/usr/bin/env bash
# The figures of real gears in docs/teeth.md (into docs/teeth/): the play along the load gear's
# revolution of scenes/servo_pid_teeth_grade.yaml (ISO 1328 class 7 wheels), and the static
# transmission error of the compliant mesh against the roll angle under the motor's stall torque,
# exact wheels and class 7, with the tooth pairs in contact (all from `gearsim analyze --json`).
#   scripts/real_gear_figures.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
out=${2:-docs/teeth}
root="$(cd "$(dirname "$0")/.." && pwd)"
source "$root/scripts/ran.sh"
gearsim="$build/gearsim"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
ran "$gearsim" analyze "$root/scenes/servo_pid_teeth_grade.yaml" --json > "$work/grade.json"
ran "$gearsim" analyze "$root/scenes/servo_pid_teeth.yaml" --json \
  --set plant.meshes.motor_load.tooth_stiffness=iso6336 > "$work/exact.json"
python3 - "$work/grade.json" "$work/exact.json" "$out" <<'PY'
import json, sys
grade = json.load(open(sys.argv[1]))["meshes"]["motor_load"]
exact = json.load(open(sys.argv[2]))["meshes"]["motor_load"]
out = sys.argv[3]
with open(f"{out}/play_along_revolution.dat", "w") as f:
    f.write("# load_gear_deg play_deg (servo_pid_teeth_grade.yaml, computed from the runout and pitch deviations)\n")
    for p in grade["play_along_revolution"]:
        f.write(f"{p['driven_deg']:.1f} {p['play_deg']:.6f}\n")
with open(f"{out}/loaded_te.dat", "w") as f:
    f.write("# roll_deg deflection_um pairs (exact wheels), then roll_deg deflection_um pairs (class 7)\n")
    for a, b in zip(exact["loaded_te"], grade["loaded_te"]):
        f.write(f"{a['roll_deg']:.5f} {a['deflection_um']:.6f} {a['pairs']} "
                f"{b['roll_deg']:.5f} {b['deflection_um']:.6f} {b['pairs']}\n")
PY
cat > "$out/real_gears.gp" <<'GP'
# scripts/real_gear_figures.sh: the play along the revolution and the loaded transmission error.
# Rerun with `gnuplot real_gears.gp` in docs/teeth.
set terminal pngcairo size 1000,420 font ",11" noenhanced
set grid
set output "play_along_revolution.png"
set xlabel "load gear angle (deg)"
set ylabel "play (deg)"
set xrange [0:360]
set xtics 45
set key bottom right
plot "play_along_revolution.dat" using 1:2 with lines lw 2 title "class 7 wheels: the play along the load gear's revolution, computed from both runouts and pitch deviations"
set terminal pngcairo size 1000,800 font ",11" noenhanced
set output "loaded_te.png"
set key top right
set multiplot layout 2,1
set xlabel "load gear roll (deg): one mesh period, 360/40 = 9 deg"
set xrange [0:9]
set xtics 1
set ylabel "deflection along the line of action (um)"
set y2label "tooth pairs"
set y2range [0:3]
set y2tics 1
set ytics nomirror
plot "loaded_te.dat" using 1:2 with lines lw 2 title "exact wheels: static TE under 0.2065 N m (c' b alone, 1.75 c' b in two)", \
     "" using 1:3 axes x1y2 with steps lw 1 title "tooth pairs in contact"
plot "loaded_te.dat" using 4:5 with lines lw 2 title "class 7 wheels: pitch deviations above the deflection leave one pair loaded", \
     "" using 4:6 axes x1y2 with steps lw 1 title "tooth pairs in contact"
unset multiplot
GP
(cd "$out" && gnuplot real_gears.gp)
