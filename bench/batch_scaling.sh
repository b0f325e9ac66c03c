#!/usr/bin/env bash
# Runs bench/batch_bench.cc (200 servo runs: direct, batch -j 1, batch -j 2) and prints the
# throughputs and the two ratios: the scaling -j 2 / -j 1 and the batch machinery's overhead per
# run (-j 1 against direct calls).
#   bench/batch_scaling.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
"$build/bench/batch_bench" --benchmark_format=json > "$build/batch_bench.json"
python3 - "$build/batch_bench.json" <<'PY'
import json, sys
rates = {b["name"].split("/iterations")[0]: b["runs_per_s"] for b in json.load(open(sys.argv[1]))["benchmarks"]}
direct, one, two = rates["BM_Direct"], rates["BM_Batch/1"], rates["BM_Batch/2"]
print(f"direct      {direct:.3f} runs/s")
print(f"batch -j 1  {one:.3f} runs/s")
print(f"batch -j 2  {two:.3f} runs/s")
print(f"scaling -j 2 / -j 1       {two / one:.3f}  (target >= 1.8)")
print(f"overhead per run (-j 1)   {100 * (direct / one - 1):+.2f} %  (target < 5 %)")
PY
