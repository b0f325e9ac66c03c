#!/usr/bin/env bash
# Instructions per physics step (callgrind, noise-free) of gearsim's servo run and of MuJoCo's
# models of the same train (bench/mujoco_bench.cc), and their ratios: the figure the performance work steers by.
#   bench/mujoco_instructions.sh [BUILD_DIR]      (needs valgrind and a build with libmujoco-dev)
set -euo pipefail
build=${1:-build}
bench="$build/bench/mujoco_bench"
[ -x "$bench" ] || { echo "no $bench: apt-get install libmujoco-dev, then reconfigure" >&2; exit 2; }
steps=50000  # scenes/servo_pid_backlash.yaml: 5 s at dt = 1e-4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
count() {  # $1 name, $2 the function to count, $3 the benchmark filter
  valgrind --tool=callgrind --callgrind-out-file="$work/$1" --toggle-collect="$2" "$bench" \
    --benchmark_filter="$3" > /dev/null 2> "$work/$1.log"
  sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/$1.log"
}
gearsim=$(count gearsim '*BM_Gearsim*' '^Gearsim/single')
reduced=$(count reduced '*RunMujoco*' '^MujocoEuler/single')
four=$(count four '*RunMujoco*' '^MujocoEulerFourBodies/single')
python3 - "$steps" "$gearsim" "$reduced" "$four" <<'PY'
import sys
steps, gearsim, reduced, four = (int(v) for v in sys.argv[1:])
rows = [("gearsim run (Bullet: 4 bodies on 2 links, 1 row)", gearsim),
        ("MuJoCo Euler, 4 bodies (equalities + tendon range)", four),
        ("MuJoCo Euler, 2 sides of the mesh (tendon range)", reduced)]
print(f"{'':52s} {'instructions/step':>18s} {'gearsim / this':>15s}")
for name, total in rows:
    print(f"{name:52s} {total / steps:18.0f} {gearsim / total:15.2f}")
PY
