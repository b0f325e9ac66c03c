#!/usr/bin/env bash
# README command (a): install, build, run the default servo scene; prints its metrics and writes
# out/servo_pid/timeseries.csv, out/servo_pid/metrics.json and the video out/servo_pid/servo_pid.mp4
# (1280x720, 30 fps, H.264).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
# Only what building and running need (the set "run"): no test tools, no Python module.
"$root/scripts/install_deps.sh" run
"$root/scripts/build.sh" "$root/build" -DGEARSIM_BUILD_TESTS=OFF -DGEARSIM_BUILD_BENCH=OFF
cd "$root"
./build/gearsim run scenes/servo_pid.yaml --out out/servo_pid --video out/servo_pid/servo_pid.mp4
