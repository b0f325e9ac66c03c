#!/usr/bin/env bash
# The figures and the table of the teeth law in docs/teeth.md (into docs/teeth/): a frame of meshing teeth,
# the transmission error against the load angle, and the teeth law beside the dead zone on the
# same play (the PID step, the kicked hunting cycle, the play).
#   scripts/teeth_figures.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
out=${2:-docs/teeth}
root="$(cd "$(dirname "$0")/.." && pwd)"
source "$root/scripts/ran.sh"
gearsim="$build/gearsim"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
play_deg=$(ran "$gearsim" run "$root/scenes/servo_pid_teeth.yaml" --out "$work/step" |
  sed -n 's/^teeth .*play \([0-9.]*\) deg computed.*/\1/p')
# The frame: close on the motor-load mesh (the motor gear left, the load gear right) while the
# load turns under the step.
ran "$gearsim" run "$root/scenes/servo_pid_teeth.yaml" --out "$work/frame" --frames "$work/frames" \
  --set simulation.duration_s=1.05 --set metrics.steady_state_window_s=0.01 \
  --set "render.eye_m=[-0.0095, 0.0, 0.016]" --set "render.target_m=[-0.0095, 0.0, 0]" \
  --set render.field_of_view_deg=30 > /dev/null
cp "$(ls "$work"/frames/*.png | tail -1)" "$out/meshing_teeth.png"
# Transmission error and tooth pairs against the load angle while the step turns the load.
# The deviation from the rigid flank, TE -+ b/2, shows what the contact adds to the play.
python3 - "$work/step/timeseries.csv" "$out/transmission_error.dat" "$play_deg" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
half = 0.5 * math.radians(float(sys.argv[3]))
with open(sys.argv[2], "w") as f:
    f.write("# load_deg transmission_error_urad deviation_from_the_flank_urad tooth_pairs\n")
    for r in rows:
        t = float(r["t_s"])
        if 1.0 <= t <= 1.25 and r["motor_load.tooth_pairs"] != "0":
            te = float(r["motor_load.transmission_error_rad"])
            f.write(f"{math.degrees(float(r['load_gear.angle_rad'])):.6f} {1e6 * te:.4f} "
                    f"{1e6 * (te - math.copysign(half, te)):.5f} {r['motor_load.tooth_pairs']}\n")
PY
cat > "$out/transmission_error.gp" <<'GP'
# scripts/teeth_figures.sh: transmission error of the motor-load mesh while the PID step turns the
# load (servo_pid_teeth.yaml, samples in contact only). Rerun with `gnuplot transmission_error.gp`.
set terminal pngcairo size 1000,800 font ",11" noenhanced
set output "transmission_error.png"
set multiplot layout 3,1
set xlabel "load gear angle (deg)"
set grid
set ylabel "TE (urad)"
plot "transmission_error.dat" using 1:2 with linespoints pt 7 ps 0.4 title "motor_load.transmission_error_rad: driving flank, then the braking flank"
set ylabel "TE -+ b/2 (urad)"
plot "transmission_error.dat" using 1:3 with linespoints pt 7 ps 0.4 title "the same, less the rigid flank's half play: the contact's own deflection"
set ylabel "tooth pairs"
set yrange [0.5:2.5]
set ytics 1
plot "transmission_error.dat" using 1:4 with steps title "motor_load.tooth_pairs (the mesh period: 360/40 = 9 deg)"
unset multiplot
GP
(cd "$out" && gnuplot transmission_error.gp)
# The teeth law beside the dead zone on the same play.
step=(--set reference.amplitude_deg=10 --set metrics.settling_band_pct=5)
kick=(--set plant.load_kick.time_s=3 --set plant.load_kick.speed_deg_s=15)
lumped=(--set "plant.meshes.motor_load.backlash_deg=$play_deg")
ran "$gearsim" run "$root/scenes/servo_pid_teeth.yaml" --out "$work/t_step" "${step[@]}" > "$work/t_step.txt"
ran "$gearsim" run "$root/scenes/servo_pid_backlash.yaml" --out "$work/d_step" "${step[@]}" "${lumped[@]}" > /dev/null
ran "$gearsim" run "$root/scenes/servo_pid_teeth.yaml" --out "$work/t_kick" "${kick[@]}" > /dev/null
ran "$gearsim" run "$root/scenes/servo_pid_backlash.yaml" --out "$work/d_kick" "${kick[@]}" "${lumped[@]}" > /dev/null
python3 - "$work" "$root/scripts" > "$out/cross_validation.md" <<'PY'
import json, math, sys
sys.path.insert(0, sys.argv[2])
from hunting_cycle import hunting_cycle
w = sys.argv[1]
def metrics(d):
    return json.load(open(f"{w}/{d}/metrics.json"))
def cycle(name):
    return hunting_cycle(f"{w}/{name}")
t, d = metrics("t_step"), metrics("d_step")
tm = t["tooth_meshes"]["motor_load"]
(tp, tT), (dp, dT) = cycle("t_kick"), cycle("d_kick")
print("Made by `scripts/teeth_figures.sh` (servo_pid_teeth.yaml against servo_pid_backlash.yaml on the same play).\n")
print("| | teeth | dead zone | difference |")
print("|---|---|---|---|")
print(f"| play (deg): computed / measured by the probe | {math.degrees(tm['play_computed_rad']):.5f} / {math.degrees(tm['play_measured_rad']):.5f} | {math.degrees(tm['play_computed_rad']):.5f} | {tm['play_measured_rad'] - tm['play_computed_rad']:.1e} rad |")
print(f"| PID step r = 10 deg, d = +0.5 V: t_s (+-5 %) | {t['settling_time_s']:.3f} s | {d['settling_time_s']:.3f} s | {1e3 * (t['settling_time_s'] - d['settling_time_s']):+.0f} ms |")
print(f"| the same step: overshoot | {t['overshoot_pct']:.3f} % | {d['overshoot_pct']:.3f} % | {t['overshoot_pct'] - d['overshoot_pct']:+.3f} points |")
print(f"| kicked hunting cycle (15 deg/s at 3 s): peak-to-peak | {tp:.5f} deg | {dp:.5f} deg | {100 * (tp / dp - 1):+.3f} % |")
print(f"| the same cycle: period | {1e3 * tT:.3f} ms | {1e3 * dT:.3f} ms | {100 * (tT / dT - 1):+.3f} % |")
PY
cat "$out/cross_validation.md"
