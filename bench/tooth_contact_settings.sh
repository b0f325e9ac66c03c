#!/usr/bin/env bash
# The measurements behind the teeth law's defaults (plant.tooth_contact, docs/model.md section 5):
# scenes/servo_pid_teeth.yaml kicked at 3 s (15 deg/s) into its hunting cycle, once per setting,
# against the dead-zone law on the same play. Per row: the measured play's error against the
# computed one, the cycle's peak-to-peak and period against the dead zone's, and the wall time
# against the dead zone's (same script, same machine, one run each: wall time moves by tens of %).
#   bench/tooth_contact_settings.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
out=${2:-$(mktemp -d)}
mkdir -p "$out"
gearsim="$build/gearsim"
scenes="$(cd "$(dirname "$0")/.." && pwd)/scenes"
kick=(--set plant.load_kick.time_s=3 --set plant.load_kick.speed_deg_s=15)
run() {  # name, scene, extra --set arguments...
  local name=$1 scene=$2
  shift 2
  local start end
  start=$(date +%s.%N)
  "$gearsim" run "$scenes/$scene" --out "$out/$name" "${kick[@]}" "$@" > /dev/null
  end=$(date +%s.%N)
  echo "$name $(echo "$end - $start" | bc)" >> "$out/times.txt"
}
: > "$out/times.txt"
run dead_zone servo_pid_backlash.yaml --set plant.meshes.motor_load.backlash_deg=0.97403289
run default servo_pid_teeth.yaml
for s in 1 10 1000; do run "world_scale=$s" servo_pid_teeth.yaml --set plant.tooth_contact.world_scale=$s; done
for m in 1e-5 1e-4 5e-3; do run "margin_mm=$m" servo_pid_teeth.yaml --set plant.tooth_contact.margin_mm=$m; done
for e in 0 0.8; do run "erp=$e" servo_pid_teeth.yaml --set plant.tooth_contact.erp=$e; done
for i in 5 20 50; do run "solver_iterations=$i" servo_pid_teeth.yaml --set plant.tooth_contact.solver_iterations=$i; done
python3 - "$out" "$(dirname "$scenes")/scripts" <<'PY'
import json, math, sys
sys.path.insert(0, sys.argv[2])
from hunting_cycle import hunting_cycle
out = sys.argv[1]
times = dict(line.split() for line in open(f"{out}/times.txt"))
def cycle(name):
    return hunting_cycle(f"{out}/{name}")
p2p0, period0 = cycle("dead_zone")
t0 = float(times["dead_zone"])
print(f"dead zone: cycle {p2p0:.5f} deg peak-to-peak, period {1e3 * period0:.3f} ms, {t0:.2f} s wall")
print("| setting | play error (rad) | p2p / dead zone - 1 | period / dead zone - 1 | wall / dead zone |")
print("|---|---|---|---|---|")
for name in times:
    if name == "dead_zone":
        continue
    m = json.load(open(f"{out}/{name}/metrics.json"))["tooth_meshes"]["motor_load"]
    p2p, period = cycle(name)
    print(f"| {name} | {m['play_measured_rad'] - m['play_computed_rad']:.2e} | {p2p / p2p0 - 1:+.2e} |"
          f" {period / period0 - 1:+.2e} | {float(times[name]) / t0:.1f} |")
PY
