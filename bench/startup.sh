#!/usr/bin/env bash
# Start-up of `gearsim run` without pictures: a 10 ms servo run (10 control periods, 100 physics
# steps), against the yardstick of the same executable doing nothing (`gearsim --version`: the
# dynamic loader and static set-up every run pays). Prints wall time (min and median of N runs
# each, interleaved), peak memory, and with valgrind the instructions of each and their ratio.
#   bench/startup.sh [BUILD_DIR] [N]
set -euo pipefail
build=${1:-build}
runs=${2:-30}
gearsim="$build/gearsim"
root="$(cd "$(dirname "$0")/.." && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
short=(run "$root/scenes/servo_pid.yaml" --set simulation.duration_s=0.01 --set reference.time_s=0
  --set metrics.steady_state_window_s=0.005 --set metrics.late_window_s=0.005 --quiet)

"$gearsim" "${short[@]}" --out "$work/check" > /dev/null  # fails loudly if the scene is refused
TIMEFORMAT=%R
for i in $(seq "$runs"); do
  { time "$gearsim" "${short[@]}" --out "$work/run$i" > /dev/null; } 2>> "$work/run.times"
  { time "$gearsim" --version > /dev/null; } 2>> "$work/version.times"
done
peak_run=$(/usr/bin/time -f %M "$gearsim" "${short[@]}" --out "$work/peak" 2>&1 > /dev/null)
peak_version=$(/usr/bin/time -f %M "$gearsim" --version 2>&1 > /dev/null)

count() {  # instructions of one process
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.$1" "${@:2}" > /dev/null 2> "$work/cg.$1.log"
  sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/cg.$1.log"
}
if command -v valgrind > /dev/null; then
  instr_run=$(count run "$gearsim" "${short[@]}" --out "$work/cg_run")
  instr_version=$(count version "$gearsim" --version)
else
  instr_run=0 instr_version=0
fi
python3 - "$work/run.times" "$work/version.times" "$peak_run" "$peak_version" \
  "$instr_run" "$instr_version" <<'PY'
import statistics, sys
run = sorted(float(t) * 1e3 for t in open(sys.argv[1]))
version = sorted(float(t) * 1e3 for t in open(sys.argv[2]))
peak_run, peak_version, instr_run, instr_version = (int(v) for v in sys.argv[3:])
print(f"{'':34s} {'wall min':>9s} {'median':>8s} {'peak':>9s} {'instructions':>13s}")
for name, times, peak, instr in [("gearsim run, 10 ms servo scene", run, peak_run, instr_run),
                                 ("gearsim --version (yardstick)", version, peak_version,
                                  instr_version)]:
    print(f"{name:34s} {times[0]:7.1f}ms {statistics.median(times):6.1f}ms "
          f"{peak / 1024:6.1f}MiB {instr / 1e6:11.2f} M")
if instr_version:
    print(f"run / yardstick: instructions {instr_run / instr_version:.2f}, "
          f"wall (medians) {statistics.median(run) / statistics.median(version):.2f}")
PY
