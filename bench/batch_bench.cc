// Batch throughput: 200 servo runs (scenes/servo_pid_backlash.yaml, 5 s each, the play swept
// over 0..2 deg) through `gearsim batch`'s machinery at -j 1 and -j 2, against the same 200 runs
// called directly in one process (no fork, no result files, no summary).
//
//   direct     LoadScenario + RunScenario per point, sequentially
//   batch/J    RunBatch with J worker processes into a fresh folder
// Counter runs_per_s. The ratios that matter: batch/2 over batch/1 (scaling on 2 cores, target
// >= 1.8) and batch/1 over direct (the machinery's overhead per run, target < 5 %);
// bench/batch_scaling.sh prints both.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "sim/batch.h"
#include "sim/run.h"
#include "sim/scenario_loader.h"

namespace {

constexpr int kRuns = 200;

const gearsim::sim::Sweep& TheSweep() {
  static const gearsim::sim::Sweep sweep = gearsim::sim::LoadSweepText(
      "base: servo_pid_backlash.yaml\n"
      "axes:\n"
      "  - {key: plant.meshes.motor_load.backlash_deg, linspace: {start: 0, stop: 2, count: " +
          std::to_string(kRuns) + "}}\n",
      std::string(GEARSIM_SOURCE_DIR) + "/scenes/bench.sweep.yaml");
  return sweep;
}

void Rate(benchmark::State& state) {
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(kRuns) * state.iterations(),
                                                    benchmark::Counter::kIsRate);
}

void BM_Direct(benchmark::State& state) {
  const gearsim::sim::Sweep& sweep = TheSweep();
  for (auto _ : state) {
    for (const auto& point : sweep.points) {
      const auto config = gearsim::sim::LoadScenario(sweep.base_scene, point.overrides);
      benchmark::DoNotOptimize(gearsim::sim::RunScenario(config).metrics.iae);
    }
  }
  Rate(state);
}
BENCHMARK(BM_Direct)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

void BM_Batch(benchmark::State& state) {
  const gearsim::sim::Sweep& sweep = TheSweep();
  const auto out = std::filesystem::temp_directory_path() / "gearsim_batch_bench";
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(out);
    state.ResumeTiming();
    gearsim::sim::BatchOptions options;
    options.out = out;
    options.jobs = static_cast<int>(state.range(0));
    benchmark::DoNotOptimize(gearsim::sim::RunBatch(sweep, options).ok);
  }
  Rate(state);
}
BENCHMARK(BM_Batch)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
