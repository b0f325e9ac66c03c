#include "sim/batch/sweep.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sim/core/errors.h"
#include "tests/support/files.h"

namespace gearsim::sim {
namespace {

// A sweep "written" next to the shipped scenes, so `base:` finds them.
Sweep Load(const std::string& text) {
  return LoadSweepText(text, std::string(GEARSIM_SOURCE_DIR) + "/scenes/test.sweep.yaml");
}

std::string ErrorOf(const std::string& text) {
  try {
    Load(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Axes form the product, the first slowest; linspace ends exactly at stop; zip varies together.
TEST(SweepTest, GridProductAndZip) {
  const Sweep s = Load(R"(
base: servo_pid.yaml
axes:
  - {key: plant.meshes.motor_load.backlash_deg, linspace: {start: 0, stop: 1, count: 5}}
  - zip:
      - {key: reference.amplitude_deg, values: [10, 50, 120]}
      - {key: disturbance.volts, values: [0.5, -0.5, 0.5]}
)");
  ASSERT_EQ(s.points.size(), 15u);
  EXPECT_EQ(s.keys.size(), 3u);
  EXPECT_EQ(s.points[0].values[0].second, 0.0);
  EXPECT_EQ(s.points[14].values[0].second, 1.0);
  EXPECT_EQ(s.points[3].values[0].second, 0.25);  // 4th point: backlash 0.25, second zip row
  EXPECT_EQ(s.points[4].values[1].second, 50.0);
  EXPECT_EQ(s.points[4].values[2].second, -0.5);
  EXPECT_EQ(s.points[5].overrides[1], "reference.amplitude_deg=120");
}

TEST(SweepTest, LogspaceIsGeometric) {
  const Sweep s = Load(R"(
base: servo_pid.yaml
axes: [{key: controller.kd, logspace: {start: 0.001, stop: 1, count: 4}}]
)");
  ASSERT_EQ(s.points.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.points[i].values[0].second, std::pow(10.0, i - 3), 1e-15 * std::pow(10.0, i));
  }
}

TEST(SweepTest, AnAxisOnAMissingKeyNamesTheSweepLine) {
  const std::string e = ErrorOf(R"(
base: servo_pid.yaml
axes:
  - {key: plant.meshes.motor_load.backlash_dgr, values: [0, 1]}
)");
  EXPECT_EQ(e.rfind(std::string(GEARSIM_SOURCE_DIR) +
                        "/scenes/test.sweep.yaml:4:11: plant.meshes.motor_load.backlash_dgr: "
                        "not accepted by the base scene: ",
                    0),
            0u)
      << e;
  EXPECT_NE(ErrorOf("base: servo_pid.yaml\naxes:\n  - zip:\n      - {key: controller.kp, values: "
                    "[1, 2]}\n      - {key: controller.ki, values: [1]}\n")
                .find("zipped axes need equal lengths"),
            std::string::npos);
}

// A sweep must run the values its summary shows: a key given twice, or varied by two axes, would
// show one value and run another.
TEST(SweepTest, DuplicateKeysAndTwoAxesOnOneKeyNameBothLines) {
  const std::string file = std::string(GEARSIM_SOURCE_DIR) + "/scenes/test.sweep.yaml";
  EXPECT_EQ(ErrorOf("base: servo_pid.yaml\n"
                    "axes: [{key: controller.kp, values: [1, 2]}]\n"
                    "axes: [{key: controller.kp, values: [3, 4]}]\n"),
            file + ":3:1: axes: given twice in one mapping (first at " + file +
                ":2:1); give each key once");
  EXPECT_EQ(ErrorOf("base: servo_pid.yaml\n"
                    "axes:\n"
                    "  - {key: controller.kp, values: [1, 2]}\n"
                    "  - {key: controller.ki, values: [0, 1]}\n"
                    "  - {key: controller.kp, values: [3, 4]}\n"),
            file + ":5:11: controller.kp: varied by two axes (the first at " + file +
                ":3:11); a key may have one axis (zip keys that move together)");
  EXPECT_EQ(ErrorOf("base: servo_pid.yaml\n"
                    "axes: [{key: controller.kp, values: [1, 2], values: [3]}]\n"),
            file + ":2:45: axes[0].values: given twice in one mapping (first at " + file +
                ":2:29); give each key once");
}

// Monte Carlo: the seed fixes the samples; Latin hypercube puts one sample in each stratum.
// A sweep larger than max_points (default 10000) is refused with its size, before any point is
// built; raising max_points admits it.
TEST(SweepTest, ASweepBeyondMaxPointsIsRefusedWithItsSize) {
  const std::string axes = R"(base: servo_pid.yaml
axes:
  - {key: controller.kp, linspace: {start: 10, stop: 20, count: 200}}
  - {key: controller.ki, linspace: {start: 100, stop: 150, count: 60}}
)";
  EXPECT_EQ(ErrorOf(axes), std::string(GEARSIM_SOURCE_DIR) +
                               "/scenes/test.sweep.yaml:3:3: axes: the sweep would have 12000 "
                               "points (200 x 60); the limit is max_points = 10000 (raise it up "
                               "to 1000000)");
  EXPECT_EQ(Load(axes + "max_points: 12000\n").points.size(), 12000u);
}

TEST(SweepTest, MonteCarloSeedsAndStrata) {
  auto text = [](int seed, const char* method) {
    return "base: servo_pid.yaml\nmonte_carlo:\n  samples: 50\n  seed: " + std::to_string(seed) +
           "\n  method: " + method +
           "\n  parameters:\n    - {key: controller.kp, distribution: uniform, low: 10, high: "
           "20}\n    - {key: controller.ki, distribution: normal, mean: 100, std: 5}\n";
  };
  const Sweep a = Load(text(7, "latin_hypercube")), b = Load(text(7, "latin_hypercube"));
  const Sweep c = Load(text(8, "latin_hypercube"));
  ASSERT_EQ(a.points.size(), 50u);
  std::vector<int> strata(50, 0);
  for (std::size_t i = 0; i < 50; ++i) {
    EXPECT_EQ(a.points[i].values, b.points[i].values);
    const double kp = a.points[i].values[0].second;
    ASSERT_GT(kp, 10.0);
    ASSERT_LT(kp, 20.0);
    ++strata[static_cast<int>((kp - 10.0) / 10.0 * 50)];
  }
  EXPECT_EQ(*std::min_element(strata.begin(), strata.end()), 1);
  EXPECT_EQ(*std::max_element(strata.begin(), strata.end()), 1);
  EXPECT_NE(a.points[0].values, c.points[0].values);
}

TEST(SweepTest, InverseNormalCdfIsExact) {
  for (double p : {1e-12, 1e-6, 0.01, 0.02425, 0.2, 0.5, 0.7, 0.975, 0.999999}) {
    const double x = InverseNormalCdf(p);
    EXPECT_NEAR(0.5 * std::erfc(-x / std::sqrt(2.0)), p, 1e-15 + 4e-15 * p) << p;
  }
}

// The lab's results tables (scenes/lab_tables/): every step size with d of either sign,
// docs/model.md's
// +-0.5 V for the PID and +-0.2 V for state feedback.
TEST(SweepTest, LabTablesCoverSpecsCases) {
  for (const auto& [table, volts] :
       {std::pair{"pid", 0.5}, std::pair{"feedforward", 0.2}, std::pair{"integral", 0.2}}) {
    const Sweep s =
        LoadSweep(std::string(GEARSIM_SOURCE_DIR) + "/scenes/lab_tables/" + table + ".sweep.yaml");
    ASSERT_EQ(s.points.size(), 6u) << table;
    std::vector<std::pair<double, double>> cases;
    for (const SweepPoint& p : s.points) cases.emplace_back(p.values[0].second, p.values[1].second);
    const std::vector<std::pair<double, double>> expected = {
        {10, volts}, {10, -volts}, {50, volts}, {50, -volts}, {120, volts}, {120, -volts}};
    EXPECT_EQ(cases, expected) << table;
  }
}

// Only a regular file is read as a sweep: a FIFO would be read forever.
TEST(SweepTest, ReadsOnlyRegularFiles) {
  const testing::ScratchDir scratch;
  const std::string fifo = (scratch / "fifo.yaml").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  try {
    LoadSweep(fifo);
    ADD_FAILURE() << "a FIFO loaded as a sweep";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              fifo +
                  ": (file): the sweep file is not a regular file (a FIFO, a device or a "
                  "folder)");
  }
}

}  // namespace
}  // namespace gearsim::sim
