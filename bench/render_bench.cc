// Frames per second of the renderer (draw + readback) and of draw + H.264 encode, at 640x480 and
// 1280x720, on the servo scene (three 40-tooth gears, about 10k triangles), and the whole export
// of the 5 s servo run at 30 fps, 1280x720 (simulation + render + encode).
//
//   build/bench/render_bench
//   GEARSIM_BENCH_DEFAULT_MALLOC=1 build/bench/render_bench   # without the mmap-threshold fix
// The last argument of each is the anti-aliasing: 0 none, 1 4x MSAA, 2 the edge filter, so one
// run gives their ratios. Counter fps = frames per wall second.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "render/edge_filter.h"
#include "render/renderer.h"
#include "render/video_encoder.h"
#include "sim/run/run_scenario.h"
#include "sim/run/simulator.h"
#include "sim/run/video_export.h"
#include "sim/scenario/scenario_loader.h"

namespace {

using namespace gearsim;

bool MallocFix() { return std::getenv("GEARSIM_BENCH_DEFAULT_MALLOC") == nullptr; }

enum Antialias { kNone = 0, kMsaa = 1, kEdgeFilter = 2 };

void SetAntialias(long mode, int* samples, bool* edge_filter) {
  *samples = mode == kMsaa ? 4 : 0;
  *edge_filter = mode == kEdgeFilter;
}

void ModeArgs(benchmark::internal::Benchmark* b) {
  for (const long size : {640L, 1280L}) {
    for (const long mode : {kNone, kMsaa, kEdgeFilter}) b->Args({size, size * 9 / 16, mode});
  }
}

// The scene for `duration_s`, its steady-state window shortened to fit a short run.
sim::ScenarioConfig Scene(double duration_s) {
  return sim::LoadScenario(
      std::string(GEARSIM_SOURCE_DIR) + "/scenes/servo_pid_backlash.yaml",
      {"simulation.duration_s=" + std::to_string(duration_s), "metrics.steady_state_window_s=0.1"});
}

// The servo 0.1 s into its step and a renderer of the benchmark's size.
struct Fixture {
  sim::ScenarioConfig config = Scene(1.1);
  sim::Simulator simulator{config};
  Snapshot snapshot;
  render::RenderOptions options;
  std::unique_ptr<render::Renderer> renderer;
  Camera camera;
  bool edge_filter = false;
  render::EdgeFilter filter;

  explicit Fixture(const benchmark::State& state) {
    simulator.Run();
    snapshot = sim::SnapshotOf(config, simulator, config.time.duration_s);
    options.width = static_cast<int>(state.range(0));
    options.height = static_cast<int>(state.range(1));
    options.malloc_fix = MallocFix();
    SetAntialias(state.range(2), &options.samples, &edge_filter);
    renderer = std::make_unique<render::Renderer>(options);
  }
  // The next frame: the gears turned a little; the edge filter on this thread, as for a PNG.
  render::Image Next() {
    for (auto& shape : snapshot.shapes) shape.angle_rad += 0.01;
    render::Image image = renderer->Draw(snapshot, camera);
    if (edge_filter) filter.Apply(image);
    return image;
  }
};

void BM_DrawReadback(benchmark::State& state) {
  Fixture f(state);
  long frames = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.Next());
    ++frames;
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DrawReadback)->Apply(ModeArgs)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DrawEncode(benchmark::State& state) {
  Fixture f(state);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "gearsim_bench.mp4";
  long frames = 0;
  for (auto _ : state) {
    render::VideoEncoder encoder(path, {f.options.width, f.options.height, 30, 23, "veryfast"});
    for (int i = 0; i < 60; ++i) encoder.Push(f.Next());
    encoder.Finish();
    frames += 60;
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DrawEncode)
    ->Apply(ModeArgs)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

// The default export: a 5 s servo run at 30 fps, 1280x720 (target: 3 s, anti-aliased), and the
// simulation alone, the yardstick it is measured against.
void BM_ExportServoRun(benchmark::State& state) {
  const auto config = Scene(5.0);
  sim::ExportOptions options;
  options.video = std::filesystem::temp_directory_path() / "gearsim_bench_run.mp4";
  const long mode = state.range(0);
  options.antialias = mode == kMsaa         ? sim::Antialias::kMsaa
                      : mode == kEdgeFilter ? sim::Antialias::kEdge
                                            : sim::Antialias::kNone;
  for (auto _ : state) benchmark::DoNotOptimize(sim::RunScenarioWithPictures(config, options));
}
BENCHMARK(BM_ExportServoRun)
    ->Arg(kNone)
    ->Arg(kMsaa)
    ->Arg(kEdgeFilter)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

void BM_SimulationOnly(benchmark::State& state) {
  const auto config = Scene(5.0);
  for (auto _ : state) benchmark::DoNotOptimize(sim::RunScenario(config).metrics.iae);
}
BENCHMARK(BM_SimulationOnly)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
