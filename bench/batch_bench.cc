// Batch throughput: 200 servo runs (scenes/servo_pid_backlash.yaml, 5 s each, the play swept
// over 0..2 deg) through `gearsim batch`'s machinery at -j 1 and -j 2, against the same 200 runs
// called directly in one process (no fork, no result files, no summary).
//
//   direct     LoadScenario + RunScenario per point, sequentially
//   batch/J    RunBatch with J worker processes into a fresh folder
// Counters: runs_per_s (wall), cpu_ms_per_run (user + system CPU of the process, or of its
// workers for batch: steadier than wall time on a shared VM). The ratios that matter: batch/2
// over batch/1 (scaling on 2 cores, target >= 1.8) and batch/1 over direct (the machinery's
// overhead per run, target < 5 %); bench/batch_scaling.sh runs each 3 times and prints both from
// the best runs and from CPU time.

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>
#include <string>

#include "sim/batch/batch.h"
#include "sim/run/run_outputs.h"
#include "sim/scenario/scenario_loader.h"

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

double CpuSeconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void Rate(benchmark::State& state, double cpu_s) {
  const double runs = static_cast<double>(kRuns) * state.iterations();
  state.counters["runs_per_s"] = benchmark::Counter(runs, benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_run"] = 1e3 * cpu_s / runs;
}

void BM_Direct(benchmark::State& state) {
  const gearsim::sim::Sweep& sweep = TheSweep();
  const double cpu = CpuSeconds(RUSAGE_SELF);
  for (auto _ : state) {
    for (const auto& point : sweep.points) {
      const auto config = gearsim::sim::LoadScenario(sweep.base_scene, point.overrides);
      benchmark::DoNotOptimize(gearsim::sim::RunScenario(config).metrics.iae);
    }
  }
  Rate(state, CpuSeconds(RUSAGE_SELF) - cpu);
}
BENCHMARK(BM_Direct)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

void BM_Batch(benchmark::State& state) {
  const gearsim::sim::Sweep& sweep = TheSweep();
  const auto out = std::filesystem::temp_directory_path() / "gearsim_batch_bench";
  const double cpu = CpuSeconds(RUSAGE_SELF) + CpuSeconds(RUSAGE_CHILDREN);
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(out);
    state.ResumeTiming();
    gearsim::sim::BatchOptions options;
    options.out = out;
    options.jobs = static_cast<int>(state.range(0));
    benchmark::DoNotOptimize(gearsim::sim::RunBatch(sweep, options).ok);
  }
  Rate(state, CpuSeconds(RUSAGE_SELF) + CpuSeconds(RUSAGE_CHILDREN) - cpu);
}
BENCHMARK(BM_Batch)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
