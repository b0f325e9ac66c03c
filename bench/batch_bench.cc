// Batch throughput: 200 servo runs (scenes/servo_pid_backlash.yaml, 5 s each, the play swept
// over 0..2 deg) through `gearsim batch`'s machinery at -j 1 and -j 2, against the same 200 runs
// called directly in one process (no fork, no result files, no summary).
//
//   direct/J   LoadScenario + RunScenario per point in J forked processes (every J-th point
//              each), nothing else: direct/2 over direct/1 is the most that two processes of
//              this work gain on this machine (shared caches, the host's other tenants), the
//              yardstick for the batch's scaling
//   batch/J    RunBatch with J worker processes into a fresh folder
// Counters: runs_per_s (wall), cpu_ms_per_run (user + system CPU of the process, or of its
// workers for batch: steadier than wall time on a shared VM). The ratios that matter: batch/2
// over batch/1 (scaling on 2 cores, target >= 1.9), that over direct/2 over direct/1 (the
// scaling the machine allows), and batch/1 over direct/1 (the machinery's overhead per run,
// target < 5 %); bench/batch_scaling.sh runs each 3 times and prints them from the best runs and
// from CPU time.

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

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

// Points first, first + stride, ... run in this process.
void RunDirect(std::size_t first, std::size_t stride) {
  const gearsim::sim::Sweep& sweep = TheSweep();
  for (std::size_t i = first; i < sweep.points.size(); i += stride) {
    const auto config = gearsim::sim::LoadScenario(sweep.base_scene, sweep.points[i].overrides);
    benchmark::DoNotOptimize(gearsim::sim::RunScenario(config).metrics.iae);
  }
}

void BM_Direct(benchmark::State& state) {
  TheSweep();  // parsed before the clock and the fork
  const std::size_t jobs = static_cast<std::size_t>(state.range(0));
  const double cpu = CpuSeconds(RUSAGE_SELF) + CpuSeconds(RUSAGE_CHILDREN);
  for (auto _ : state) {
    std::vector<pid_t> children;
    for (std::size_t k = 0; k < jobs; ++k) {
      const pid_t pid = fork();
      if (pid == 0) {
        RunDirect(k, jobs);
        _exit(0);
      }
      if (pid < 0) state.SkipWithError("fork failed");
      children.push_back(pid);
    }
    for (const pid_t pid : children) {
      int status = 0;
      if (pid > 0 && (waitpid(pid, &status, 0) != pid || status != 0)) {
        state.SkipWithError("a direct run's process failed");
      }
    }
  }
  Rate(state, CpuSeconds(RUSAGE_SELF) + CpuSeconds(RUSAGE_CHILDREN) - cpu);
}
BENCHMARK(BM_Direct)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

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
