#!/usr/bin/env bash
# Checks that a restructuring changed no output: runs the same commands with two gearsim binaries
# (every shipped scene's run and analyses, plots and overlays, the designs and tunes, a batch, its
# shards and their merge, a study, a video, two refusals) and compares every file they write and
# everything they print, byte for byte. Only what a clock decides is masked: wall times, frame
# rates, progress rates, and the start and finish stamps of a manifest.
#   scripts/same_outputs.sh OLD_GEARSIM NEW_GEARSIM [WORK_DIR]
# Exit 0 when all is identical; else 1, listing what differs (`diff` the two trees in WORK_DIR).
set -euo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
work=$(realpath -m "${3:-$(mktemp -d)}")
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"

# Both binaries write into the same folder, so the paths they print are the same.
outputs() {
  local gearsim=$1 out="$work/out" n=0
  rm -rf "$out"
  mkdir -p "$out/stdout"
  r() {
    n=$((n + 1))
    local code=0
    "$gearsim" "$@" > "$out/stdout/$n.txt" 2> "$out/stdout/$n.err" || code=$?
    echo "exit $code" >> "$out/stdout/$n.txt"
  }
  for scene in scenes/*.yaml; do
    local name
    name=$(basename "$scene" .yaml)
    r run "$scene" --out "$out/run/$name"
    r analyze "$scene" --json
    r analyze "$scene"
  done
  r run scenes/servo_pid_backlash.yaml --out "$out/plotrun" --plot
  r run scenes/servo_pid.yaml --out "$out/plotrun2"
  r plot "$out/plotrun" "$out/plotrun2" --out "$out/overlay" --time 0.9:1.6
  r run scenes/maglev_cascade.yaml --out "$out/maglevplot" --plot
  r plot "$out/maglevplot" "$out/run/maglev_lead" --out "$out/maglevoverlay"
  r run scenes/servo_pid_teeth.yaml --out "$out/teethplot" --plot --set simulation.duration_s=1.5
  r analyze scenes/servo_pid.yaml --bode "$out/bode.csv"
  r design pid --damping 0.7 --phase-margin 65 --retune 9,10,4.5 --derivative-filter 0.001 \
    --write-scene "$out/pid.yaml" --verify
  r design pid --write-scene "$out/pid_default.yaml" --verify
  r design place --write-scene "$out/place.yaml" --verify
  r design integral --write-scene "$out/integral.yaml"
  r design tune scenes/servo_pid.yaml --verify --write-scene "$out/tuned.yaml"
  r design tune scenes/maglev_cascade.yaml --structure cascade:1/3,2/2 \
    --write-scene "$out/tuned_maglev.yaml" --scan 64 --searches 2
  r batch scenes/lab_tables/pid.sweep.yaml -j 2 --out "$out/batch" -q
  r batch scenes/lab_tables/pid.sweep.yaml -j 1 --out "$out/shard1" --shard 1/2
  r batch scenes/lab_tables/pid.sweep.yaml -j 1 --out "$out/shard2" --shard 2/2
  r merge "$out/shard1" "$out/shard2" --out "$out/merged"
  r study backlash --play-deg 0:1:0.5 --map-gain-scale 0.5:1:0.5 --max-cycle-deg 0.3 \
    --out "$out/study" -q
  r run scenes/servo_pid_backlash.yaml --video "$out/v.mp4" --frames "$out/frames" \
    --set simulation.duration_s=0.3 --set reference.time_s=0.1 \
    --set metrics.steady_state_window_s=0.1 --size 320x240 --out "$out/videorun"
  r run scenes/servo_pid.yaml --set controler.kp=3
  r run scenes/servo_pid.yaml --fps inf
}

echo "old: $old"
outputs "$old"
rm -rf "$work/old" && mv "$work/out" "$work/old"
echo "new: $new"
outputs "$new"
rm -rf "$work/new" && mv "$work/out" "$work/new"

mask() {
  sed -E 's/"wall_s": ?[0-9.e+-]+/"wall_s":X/g; s/[0-9.]+ s wall/X s wall/g; s/in [0-9.]+ s/in X s/g;
          s/"(started|finished)": "[^"]*"/"\1": X/g; s/[0-9.]+ fps drawn/X fps drawn/g; s/[0-9.]+ runs\/s/X runs\/s/g' "$1"
}
same=0
different=0
while IFS= read -r file; do
  if [[ ! -f "$work/new/$file" ]]; then
    echo "only in old: $file"
    different=$((different + 1))
  elif cmp -s "$work/old/$file" "$work/new/$file" ||
    { [[ "$file" != *.png && "$file" != *.mp4 ]] &&
      cmp -s <(mask "$work/old/$file") <(mask "$work/new/$file"); }; then
    same=$((same + 1))
  else
    echo "differs: $file"
    different=$((different + 1))
  fi
done < <(cd "$work/old" && find . -type f | sort)
while IFS= read -r file; do
  [[ -f "$work/old/$file" ]] || { echo "only in new: $file"; different=$((different + 1)); }
done < <(cd "$work/new" && find . -type f | sort)
echo "identical $same, different $different (in $work)"
[[ "$different" == 0 ]]
