#!/usr/bin/env bash
# Runs bench/batch_bench.cc (200 servo runs: direct in 1 and 2 processes, batch -j 1 and -j 2)
# and prints the throughputs and the ratios: the batch's scaling -j 2 / -j 1, the same for the
# bare runs (the machine's own ceiling), and the batch machinery's overhead per run (-j 1
# against direct calls).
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
rows = [("BM_Direct/1", "direct -j 1"), ("BM_Direct/2", "direct -j 2"),
        ("BM_Batch/1", "batch -j 1 "), ("BM_Batch/2", "batch -j 2 ")]
for name, label in rows:
    print(f"{label}  best {best[name]:.3f} runs/s of {', '.join(f'{r:.3f}' for r in rates[name])};"
          f" CPU {min(cpu[name]):.1f} ms per run")
machine = best["BM_Direct/2"] / best["BM_Direct/1"]
scaling = best["BM_Batch/2"] / best["BM_Batch/1"]
print(f"scaling -j 2 / -j 1, batch        {scaling:.3f}  (target >= 1.9)")
print(f"scaling -j 2 / -j 1, direct runs  {machine:.3f}  (what two processes of this work gain here)")
print(f"batch's scaling / the machine's   {scaling / machine:.3f}")
print(f"overhead per run, wall (-j 1)     {100 * (best['BM_Direct/1'] / best['BM_Batch/1'] - 1):+.2f} %  (target < 5 %)")
print(f"overhead per run, CPU (-j 1)      {100 * (min(cpu['BM_Batch/1']) / min(cpu['BM_Direct/1']) - 1):+.2f} %")
PY
