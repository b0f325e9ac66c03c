#!/usr/bin/env bash
# Runs bench/batch_bench.cc (200 servo runs: direct, batch -j 1, batch -j 2) and prints the
# throughputs and the two ratios: the scaling -j 2 / -j 1 and the batch machinery's overhead per
# run (-j 1 against direct calls).
#   bench/batch_scaling.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
# Three repetitions each; the best wall rate of each stands (a shared VM only ever slows a run).
"$build/bench/batch_bench" --benchmark_format=json --benchmark_repetitions=3 \
  > "$build/batch_bench.json"
python3 - "$build/batch_bench.json" <<'PY'
import json, sys
rates, cpu = {}, {}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b.get("run_type") != "iteration":
        continue
    name = b["name"].split("/iterations")[0].split("/repeats")[0]
    rates.setdefault(name, []).append(b["runs_per_s"])
    cpu.setdefault(name, []).append(b["cpu_ms_per_run"])
best = {k: max(v) for k, v in rates.items()}
for name, label in [("BM_Direct", "direct    "), ("BM_Batch/1", "batch -j 1"), ("BM_Batch/2", "batch -j 2")]:
    print(f"{label}  best {best[name]:.3f} runs/s of {', '.join(f'{r:.3f}' for r in rates[name])};"
          f" CPU {min(cpu[name]):.1f} ms per run")
print(f"scaling -j 2 / -j 1            {best['BM_Batch/2'] / best['BM_Batch/1']:.3f}  (target >= 1.8)")
print(f"overhead per run, wall (-j 1)  {100 * (best['BM_Direct'] / best['BM_Batch/1'] - 1):+.2f} %  (target < 5 %)")
print(f"overhead per run, CPU (-j 1)   {100 * (min(cpu['BM_Batch/1']) / min(cpu['BM_Direct']) - 1):+.2f} %")
PY
