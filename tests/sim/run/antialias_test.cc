// Anti-aliasing against its own truth: the same frame drawn at 4x the width and height with one
// sample per pixel and averaged over each 4x4 block (16 samples per pixel, a box filter) is what
// a pixel's coverage would give. 4x MSAA and the edge filter are both measured against it, and
// against no anti-aliasing at all.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "render/edge_filter.h"
#include "render/image.h"
#include "render/renderer.h"
#include "sim/run/simulator.h"
#include "sim/run/video_export.h"
#include "sim/scenario/scenario_loader.h"
#include "tests/support/files.h"
#include "tests/support/tested_gl.h"

namespace gearsim::render {
namespace {

constexpr int kWidth = 640, kHeight = 480, kScale = 4;

Image Draw(const Snapshot& snapshot, int width, int height, int samples) {
  RenderOptions options;
  options.width = width;
  options.height = height;
  options.samples = samples;
  options.hud = false;  // the HUD's font size follows the frame height: not the same picture
  Renderer renderer(options);
  Camera camera;
  camera.preset = CameraPreset::kIso;
  return renderer.Draw(snapshot, camera);
}

// Each kScale x kScale block's mean, rounded.
Image BoxDown(const Image& big) {
  Image small;
  small.width = big.width / kScale;
  small.height = big.height / kScale;
  small.rgb.resize(static_cast<std::size_t>(small.width) * small.height * 3);
  for (int y = 0; y < small.height; ++y) {
    for (int x = 0; x < small.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < kScale; ++dy) {
          for (int dx = 0; dx < kScale; ++dx) {
            sum +=
                big.rgb[(static_cast<std::size_t>(y * kScale + dy) * big.width + x * kScale + dx) *
                            3 +
                        c];
          }
        }
        small.rgb[(static_cast<std::size_t>(y) * small.width + x) * 3 + c] =
            static_cast<std::uint8_t>((sum + kScale * kScale / 2) / (kScale * kScale));
      }
    }
  }
  return small;
}

// Root mean square difference over every channel of the pixels where the reference or the image
// differs from its plain one-sample version: the edges, where anti-aliasing acts.
double EdgeError(const Image& image, const Image& reference, const Image& aliased) {
  double sum = 0.0;
  long count = 0;
  for (std::size_t p = 0; p < image.rgb.size(); p += 3) {
    bool edge = false;
    for (int c = 0; c < 3; ++c) edge |= std::abs(reference.rgb[p + c] - aliased.rgb[p + c]) > 2;
    if (!edge) continue;
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(image.rgb[p + c]) - reference.rgb[p + c];
      sum += d * d;
      ++count;
    }
  }
  return count ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

TEST(AntialiasTest, TheEdgeFilterComesCloseToCoverage) {
  const sim::ScenarioConfig config =
      sim::LoadScenario(std::string(GEARSIM_SOURCE_DIR) + "/scenes/servo_pid_backlash.yaml",
                        {"simulation.duration_s=1.6"});
  sim::Simulator simulator(config);
  simulator.Run();
  const Snapshot snapshot = sim::SnapshotOf(config, simulator, config.time.duration_s);
  const Image reference = BoxDown(Draw(snapshot, kScale * kWidth, kScale * kHeight, 0));
  const Image aliased = Draw(snapshot, kWidth, kHeight, 0);
  const Image msaa = Draw(snapshot, kWidth, kHeight, 4);
  const Image filtered = FilterEdges(aliased);
  const double none = EdgeError(aliased, reference, aliased);
  const double multisampled = EdgeError(msaa, reference, aliased);
  const double edge = EdgeError(filtered, reference, aliased);
  std::printf(
      "edge-pixel RMS error against 16 samples per pixel: none %.2f, 4x MSAA %.2f, "
      "edge filter %.2f (of 255)\n",
      none, multisampled, edge);
  if (const char* dir = std::getenv("GEARSIM_ANTIALIAS_FRAMES")) {  // to look at them
    WritePng(std::string(dir) + "/reference.png", reference);
    WritePng(std::string(dir) + "/none.png", aliased);
    WritePng(std::string(dir) + "/msaa4.png", msaa);
    WritePng(std::string(dir) + "/edge_filter.png", filtered);
  }
  // Measured (2026-12-19): none 24.60, MSAA 10.43, edge filter 13.57: the filter takes off 45 %
  // of the error MSAA takes off 58 % of (fine teeth, a pixel or two wide, are beyond any
  // post-process). The bounds keep that, with room for another Mesa's rasterization.
  EXPECT_LT(multisampled, 0.5 * none);  // the yardstick does what it is for
  EXPECT_LT(edge, 0.62 * none);
  EXPECT_LT(edge, 1.4 * multisampled);
}

// A straight edge between two grey levels, y = y0 + slope x, drawn with one sample at each pixel
// centre, or with each pixel's exact share of the dark side (the area under the line inside the
// pixel, integrated in closed form along each column).
Image HalfPlane(double slope, double y0, bool coverage) {
  Image image;
  image.width = 96;
  image.height = 64;
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  constexpr double kDark = 40.0, kLight = 220.0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      double dark = 0.0;  // the share of pixel [x, x+1] x [y, y+1] below the line
      if (!coverage) {
        dark = (y + 0.5) < y0 + slope * (x + 0.5) ? 1.0 : 0.0;
      } else {
        // The column's dark height at u is clamp(y0 + slope u - y, 0, 1): integrate numerically
        // finely enough to be exact to the byte (the integrand is piecewise linear).
        constexpr int kSteps = 256;
        for (int k = 0; k < kSteps; ++k) {
          const double u = x + (k + 0.5) / kSteps;
          dark += std::clamp(y0 + slope * u - y, 0.0, 1.0) / kSteps;
        }
      }
      const double v = dark * kDark + (1.0 - dark) * kLight;
      for (int c = 0; c < 3; ++c) {
        image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3 + c] =
            static_cast<std::uint8_t>(std::lround(v));
      }
    }
  }
  return image;
}

// On a shallow straight edge the filter's ramps come near the pixels' true coverage, and a
// picture without edges is left exactly as it was.
TEST(AntialiasTest, TheEdgeFilterRampsAShallowEdgeTowardsItsCoverage) {
  for (const double slope : {0.05, 0.125, 0.3}) {
    const Image truth = HalfPlane(slope, 20.3, true);
    const Image aliased = HalfPlane(slope, 20.3, false);
    const double before = EdgeError(aliased, truth, aliased);
    const double after = EdgeError(FilterEdges(aliased), truth, aliased);
    std::printf("slope %.3f: edge-pixel RMS error against coverage %.2f aliased, %.2f filtered\n",
                slope, before, after);
    EXPECT_LT(after, 0.5 * before) << "slope " << slope << ": " << after << " vs " << before;
  }
  Image flat = HalfPlane(0.0, -5.0, false);  // the line below the image: one grey everywhere
  for (std::size_t i = 0; i < flat.rgb.size(); ++i) {
    flat.rgb[i] = static_cast<std::uint8_t>(100 + (i / 3 * 7) % 4);  // greys 3 steps apart at most
  }
  EXPECT_EQ(FilterEdges(flat), flat);  // luma steps of under 255/64 are no edge
}

// An export with the edge filter writes each frame as the filter makes it of the one-sample frame
// (through the picture module, where it runs on the frame's own path).
TEST(AntialiasTest, AnExportWithTheEdgeFilterWritesFilteredFrames) {
  const testing::ScratchDir scratch;
  const sim::ScenarioConfig config = sim::LoadScenario(
      std::string(GEARSIM_SOURCE_DIR) + "/scenes/servo_pid_backlash.yaml",
      {"simulation.duration_s=0.2", "reference.time_s=0.05", "metrics.steady_state_window_s=0.1"});
  sim::ExportOptions options;
  options.gl = kTestedGl;
  options.video_settings = {320, 240, 30, 23, "veryfast"};
  options.antialias = sim::Antialias::kNone;
  options.frames = scratch / "plain";
  sim::RunScenarioWithPictures(config, options);
  options.antialias = sim::Antialias::kEdge;
  options.frames = scratch / "filtered";
  options.video = scratch / "filtered.mp4";
  sim::RunScenarioWithPictures(config, options);
  for (const char* name : {"frame_000000.png", "frame_000005.png"}) {
    const Image plain = ReadPng(scratch / "plain" / name);
    const Image filtered = ReadPng(scratch / "filtered" / name);
    EXPECT_NE(filtered, plain) << name;
    EXPECT_EQ(filtered, FilterEdges(plain)) << name;
  }
  EXPECT_GT(std::filesystem::file_size(scratch / "filtered.mp4"), 1000u);
}

}  // namespace
}  // namespace gearsim::render
