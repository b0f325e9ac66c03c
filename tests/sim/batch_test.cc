#include "sim/batch.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;

Sweep Load(const std::string& text) {
  return LoadSweepText(text, std::string(GEARSIM_SOURCE_DIR) + "/scenes/test.sweep.yaml");
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gearsim_batch_test_" + name);
  fs::remove_all(dir);
  return dir;
}

const char* kSweep = R"(
base: servo_pid.yaml
axes:
  - {key: simulation.duration_s, values: [1.5]}
  - {key: plant.meshes.motor_load.backlash_deg, values: [0, 0.5, 1]}
  - {key: reference.amplitude_deg, values: [10, 50]}
)";

TEST(BatchTest, SummaryIsTheSameForAnyJobCountAndAfterAResume) {
  const Sweep sweep = Load(kSweep);
  const fs::path one = Fresh("j1"), two = Fresh("j2");
  const BatchCounts a = RunBatch(sweep, {one, 1, nullptr});
  const BatchCounts b = RunBatch(sweep, {two, 2, nullptr});
  EXPECT_EQ(a.total, 6u);
  EXPECT_EQ(a.ok + a.spec_failed, 6u);
  EXPECT_EQ(b.ok, a.ok);
  const std::string summary = Read(one / "summary.csv");
  EXPECT_EQ(summary, Read(two / "summary.csv"));
  // A batch killed before two points finished: their result files are missing. The rerun runs
  // only those and writes the same summary, no row missing and none twice.
  int removed = 0;
  for (const auto& entry : fs::directory_iterator(two / "runs")) {
    if (removed < 2) {
      fs::remove(entry.path());
      ++removed;
    }
  }
  const BatchCounts c = RunBatch(sweep, {two, 2, nullptr});
  EXPECT_EQ(c.skipped, 4u);
  EXPECT_EQ(Read(two / "summary.csv"), summary);
}

// Poisoned points are recorded with their status and reason; the others are fine.
TEST(BatchTest, BadPointsAreMarkedAndTheRestGoOn) {
  const Sweep sweep = Load(R"(
base: servo_pid.yaml
axes:
  - {key: simulation.duration_s, values: [1.5]}
  - zip:
      - {key: plant.amplifier.limit_V, values: [5, 1.0e12, 5, 5]}
      - {key: controller.kp, values: [14.58, 1.0e5, 14.58, 14.58]}
      - {key: plant.motor.resistance_ohm, values: [2.6, 2.6, -1, 2.6]}
)");
  const fs::path out = Fresh("poison");
  const BatchCounts counts = RunBatch(sweep, {out, 2, nullptr});
  EXPECT_EQ(counts.diverged, 1u);
  EXPECT_EQ(counts.error, 1u);
  EXPECT_EQ(counts.ok + counts.spec_failed, 2u);
  std::istringstream rows(Read(out / "summary.csv"));
  std::string header, row;
  std::getline(rows, header);
  std::vector<std::string> status;
  while (std::getline(rows, row)) {
    std::stringstream fields(row);
    std::string field;
    for (int i = 0; i < 6; ++i) std::getline(fields, field, ',');  // index, 4 keys, status
    status.push_back(field);
  }
  ASSERT_EQ(status.size(), 4u);
  EXPECT_EQ(status[1], "diverged");
  EXPECT_EQ(status[2], "error");
  EXPECT_NE(Read(out / "summary.csv").find("resistance_ohm: must be > 0"), std::string::npos);
}

}  // namespace
}  // namespace gearsim::sim
