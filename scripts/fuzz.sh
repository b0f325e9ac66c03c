#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, AddressSanitizer and UBSan, and runs each for
# SECONDS (default 60; all three at once on the machine's cores) from seeds: the shipped scenes, the
# sweep files, every regression file of tests/data/bad/ (its "# set:" lines as overrides) and the
# run folders of fuzz/seeds/run_folder/ (the plot reader's input). The
# corpus grows in DIR/corpus/ across runs. Any finding (an escaped exception, a crash, a
# sanitizer report, an input slower than 10 s, a leak) fails the script; the input is kept in
# DIR/findings/: make it a tests/data/bad/ file with its expected message once fixed.
# Usage: scripts/fuzz.sh [SECONDS] [DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-60}"
dir="${2:-$root/build-fuzz}"
CXX=clang++ cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGEARSIM_FUZZ=ON -DGEARSIM_BUILD_TESTS=OFF -DGEARSIM_BUILD_BENCH=OFF -DGEARSIM_WERROR=ON > /dev/null
cmake --build "$dir" --parallel "$(nproc)" --target scenario_fuzzer sweep_fuzzer run_folder_fuzzer

targets=(scenario sweep run_folder)
for target in "${targets[@]}"; do mkdir -p "$dir/seeds/$target" "$dir/corpus/$target"; done
mkdir -p "$dir/findings"
cp "$root"/scenes/*.yaml "$dir/seeds/scenario/"
for file in "$root"/tests/data/bad/*.yaml; do
  # The scene text, then a NUL and the overrides: the scenario target's input format.
  { cat "$file"; printf '\0'; sed -n 's/^# set: //p' "$file"; } > "$dir/seeds/scenario/$(basename "$file")"
done
cp "$root"/scenes/lab_tables/*.sweep.yaml "$dir/seeds/sweep/"
# Run folders of short runs (metrics.json, a NUL, timeseries.csv), as gearsim wrote them.
cp "$root"/fuzz/seeds/run_folder/*.bin "$dir/seeds/run_folder/"

status=0
pids=()
for target in "${targets[@]}"; do
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$dir/fuzz/${target}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$dir/findings/${target}-" \
    "$dir/corpus/$target" "$dir/seeds/$target" > "$dir/${target}.log" 2>&1 &
  pids+=($!)
done
for i in "${!targets[@]}"; do
  target=${targets[$i]}
  if wait "${pids[$i]}"; then
    echo "fuzz $target: $(grep -m1 'stat::number_of_executed_units' "$dir/$target.log" | awk '{print $2}') inputs in ${seconds} s, no finding"
  else
    echo "fuzz $target: FINDING (see $dir/$target.log and $dir/findings/)"
    tail -40 "$dir/$target.log"
    status=1
  fi
done
exit "$status"
