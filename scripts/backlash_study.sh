#!/usr/bin/env bash
# The backlash study of docs/backlash_study.md, one command: the PID, feedforward and integral servo scenes with
# the motor-load play swept over 0..2 deg in 0.1 deg steps (gearsim study backlash, 126 runs),
# the exact map's 2-D maps (play against gain scale 0.25..2.5 and restitution 0..0.9) and
# tolerance answer (the largest play keeping the cycle below 0.5 deg peak to peak, one Bullet run
# each), the video of the worst case, and the report, table and plots copied to
# docs/backlash_study/.
#   scripts/backlash_study.sh        (needs build/gearsim; GEARSIM=path to use another binary)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
source "$root/scripts/ran.sh"
gearsim=${GEARSIM:-$root/build/gearsim}
cd "$root"
ran "$gearsim" study backlash --controllers pid,feedforward,integral --play-deg 0:2:0.1 \
  --map-gain-scale 0.25:2.5:0.25 --map-restitution 0:0.9:0.1 --max-cycle-deg 0.5 \
  --video-worst --out out/backlash_study
docs=docs/backlash_study
rm -rf "$docs"
mkdir -p "$docs/plots"
# The committed copy has no video (it stays in out/backlash_study/worst.mp4).
sed 's| Video: \[worst.mp4\](worst.mp4).| Video: out/backlash_study/worst.mp4 (not committed).|' \
  out/backlash_study/report.md > "$docs/report.md"
cp out/backlash_study/summary.csv out/backlash_study/tolerance.csv "$docs/"
cp out/backlash_study/plots/*.png out/backlash_study/plots/*.svg out/backlash_study/plots/*.gp \
  out/backlash_study/plots/*.dat "$docs/plots/"
echo "wrote $docs/"
