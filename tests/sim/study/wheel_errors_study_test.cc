// The study over what a designer chooses of the wheels as made: the prediction at the play where
// the load rests, the worst over the revolution, the runout tolerance against the centre-distance
// relation, the grade's keys, and the set point swept along the revolution against Bullet.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "sim/analysis/hunting_cycles.h"
#include "sim/analysis/rest_play.h"
#include "sim/core/gear_errors.h"
#include "sim/core/text.h"
#include "sim/core/units.h"
#include "sim/study/cycle_map_report.h"
#include "sim/study/cycle_maps.h"
#include "sim/study/study.h"
#include "tests/support/files.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;
using testing::LoadScene;

// 0.04 mm of runout on the load gear of the lab's teeth scene: its ring's centre sits e = 0.02 mm
// towards +x at zero angle, away from the motor gear (at -x), so the wheels stand a + e apart
// there (the loosest place) and a - e apart half a revolution on (the tightest).
constexpr double kRunout_mm = 0.04;
const std::vector<std::string> kLoadRunout = {
    fmt::format("plant.gears.load.runout_mm={}", kRunout_mm)};

double LargestPp_deg(const ScenarioConfig& config) {
  const HuntingPrediction p = PredictHuntingCycles(config);
  const HuntingCycle* c = p.largest_attracting();
  return c ? RadToDeg(c->pp_rad) : 0.0;
}

// The exact map sees the set point only through the play there: the teeth with runout at a set
// point give the cycle of the dead zone of that play (given in deg to 17 digits: equal to 1e-12),
// and the play is the centre-distance relation at the wheel's angle (a +- e at 0 and 180 deg).
TEST(WheelErrorsStudyTest, ThePredictionTakesThePlayWhereTheLoadRests) {
  const ScenarioConfig teeth = LoadScene("servo_pid_teeth.yaml", kLoadRunout);
  const models::GearTrainParams& train = teeth.servo().train;
  for (const double set_point_deg : {360.0, 180.0, 50.0}) {
    const ScenarioConfig at = AtSetPoint(teeth, DegToRad(set_point_deg));
    const RestPlay rest = RestPlayOf(at);
    ASSERT_TRUE(rest.along_revolution);
    EXPECT_EQ(rest.set_point_rad, DegToRad(set_point_deg));
    if (set_point_deg != 50.0) {
      const double e = MmToM(0.5 * kRunout_mm) * (set_point_deg == 360.0 ? 1.0 : -1.0);
      const double by_relation =
          MeshOf(train.motor_gear, train.load_gear, e, "relation").play_at_driven_rad;
      EXPECT_NEAR(rest.play_rad, by_relation, 1e-12) << set_point_deg;
    }
    const ScenarioConfig dead_zone = LoadScene(
        "servo_pid.yaml",
        {fmt::format("plant.meshes.motor_load.backlash_deg={:.17g}", RadToDeg(rest.play_rad)),
         fmt::format("reference.amplitude_deg={:.17g}", set_point_deg)});
    const double teeth_pp = LargestPp_deg(at);
    EXPECT_GT(teeth_pp, 0.0);
    EXPECT_NEAR(teeth_pp, LargestPp_deg(dead_zone), 1e-12 * teeth_pp) << set_point_deg;
  }
  // The loosest place has the largest cycle, and the worst over the revolution is found there.
  const RevolutionWorst worst = WorstOverRevolution(teeth, DegToRad(20.0), 2);
  EXPECT_EQ(worst.set_point_deg, 360.0);
  EXPECT_EQ(worst.pp_deg, LargestPp_deg(AtSetPoint(teeth, 2.0 * kPi)));
  EXPECT_GT(worst.pp_deg, LargestPp_deg(teeth));
  const std::vector<double> places = RevolutionSetPoints_rad(teeth);
  EXPECT_EQ(places.size(), 2u + kRevolutionPlaces);
  EXPECT_EQ(places[0], kPi);  // the tightest
}

// The lab PID's cycle is homogeneous in the play (cycle_maps_test), pp = s b, and with the load
// gear's runout alone the play is largest where the wheels stand a + F_r / 2 apart. So the largest
// runout that keeps the cycle below X at every set point is where the centre-distance relation
// gives the play X / s at an error of F_r / 2: found here by bisection on MeshOf alone, and the
// study's answer must land there within its bracket, rest at the loosest place, and be confirmed
// by the Bullet run there.
TEST(WheelErrorsStudyTest, TheRunoutToleranceIsWhereTheLoosestPlayMeetsTheBound) {
  constexpr double kBound_deg = 0.82, kKickTime_s = 3.0;
  StudyOptions o;
  o.quantity = StudyQuantity::kRunout;
  o.wheels = {"load"};
  o.max_cycle_deg = kBound_deg;
  o.jobs = 2;
  const std::string scene = testing::ScenePath("servo_pid_teeth.yaml");
  const ScenarioConfig base = LoadScenario(scene);
  std::vector<StudyRow> rows;
  for (const double runout : {0.0, kRunout_mm}) {
    StudyRow row;
    row.controller = "servo_pid_teeth";
    row.scene = scene;
    row.value = runout;
    row.kick_deg_s = 20.0;
    row.overrides = {"plant.meshes.motor_load.backlash_deg=0",
                     fmt::format("plant.gears.motor.thinning_mm={:.17g}",
                                 MToMm(base.servo().train.motor_gear.thinning_m))};
    for (const std::string& entry : ValueOverrides(o, base, runout)) row.overrides.push_back(entry);
    const ScenarioConfig config = LoadScenario(scene, row.overrides);
    row.hunting = PredictHuntingCycles(config);
    row.worst = WorstOverRevolution(config, DegToRad(row.kick_deg_s), o.jobs);
    rows.push_back(row);
  }
  const models::GearTrainParams& train = base.servo().train;
  const double slope = LargestPp_deg(base) / RadToDeg(train.motor_load.backlash_rad);
  auto loosest_pp = [&](double runout_mm) {
    return slope * RadToDeg(MeshOf(train.motor_gear, train.load_gear, MmToM(0.5 * runout_mm), "r")
                                .play_at_driven_rad);
  };
  double lo = 0.0, hi = kRunout_mm;
  ASSERT_LT(loosest_pp(lo), kBound_deg);
  ASSERT_GT(loosest_pp(hi), kBound_deg);
  while (hi - lo > 1e-12) (loosest_pp(0.5 * (lo + hi)) < kBound_deg ? lo : hi) = 0.5 * (lo + hi);
  const double expected = lo;

  const std::vector<ToleranceAnswer> answers = AnswerTolerance(o, rows, kKickTime_s);
  ASSERT_EQ(answers.size(), 1u);
  const ToleranceAnswer& a = answers.front();
  ASSERT_TRUE(a.largest_value.has_value());
  const double bracket = kRunout_mm / 1024.0;
  std::printf("runout tolerance %.7f mm (relation: %.7f mm), predicted %.6f, Bullet %.6f deg\n",
              *a.largest_value, expected, a.predicted_pp_deg, a.confirmed_pp_deg);
  EXPECT_LE(*a.largest_value, expected + 1e-9);
  EXPECT_GT(*a.largest_value, expected - bracket);
  EXPECT_EQ(a.set_point_deg, 360.0);
  EXPECT_NEAR(a.predicted_pp_deg, loosest_pp(*a.largest_value), 1e-6 * kBound_deg);
  EXPECT_EQ(a.confirm_status, "ok");
  EXPECT_TRUE(a.prediction_confirmed) << a.confirmed_pp_deg;
  // No pitch deviations: the play probe in Bullet finds the computed play at the loosest place.
  EXPECT_NEAR(a.probed_play_deg, a.play_deg, 1e-3 * a.play_deg);
  const std::string text = ToleranceText(o, a);
  EXPECT_NE(text.find("at every set point of the revolution"), std::string::npos) << text;
  EXPECT_NE(text.find("runout F_r of the load gear up to"), std::string::npos) << text;
  EXPECT_NE(ToleranceCsv(o, answers).find(",play_deg,set_point_deg,predicted_pp_deg,"),
            std::string::npos);
}

// A row of a CSV file by its first cell's value, column by name.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  std::string At(std::size_t row, const char* column) const {
    return rows[row][std::find(names.begin(), names.end(), column) - names.begin()];
  }
};

Csv ReadCsv(const fs::path& file) {
  std::istringstream in(testing::ReadFile(file));
  Csv csv;
  std::string line;
  std::getline(in, line);
  csv.names = SplitFields(line, ',');
  while (std::getline(in, line)) csv.rows.push_back(SplitFields(line, ','));
  return csv;
}

int Study(const testing::ScratchDir& scratch, const std::string& args, const fs::path& out) {
  const std::string command =
      fmt::format("cd {} && {} study backlash {} -j 2 --out {} > {}/stdout.txt 2>&1",
                  GEARSIM_SOURCE_DIR, GEARSIM_CLI, args, out.string(), scratch.path().string());
  return WEXITSTATUS(std::system(command.c_str()));
}

// A grade sets each wheel's runout and pitch deviation limit to ISO 1328-1's values for it, as the
// keys it writes; the coarser class has the wider play range; and at the worst set point the
// computed play (runout and pitch deviations) is the play probe's in Bullet, and the answer's
// prediction is the Bullet run's cycle.
TEST(WheelErrorsStudyTest, AGradeSetsTheStandardsTolerancesAndItsPlayIsBulletsToo) {
  const testing::ScratchDir scratch;
  const fs::path out = scratch / "grade";
  ASSERT_EQ(Study(scratch, "scenes/servo_pid_teeth.yaml --grade 6:10:4 --max-cycle-deg 2", out), 0)
      << testing::ReadFile(scratch / "stdout.txt");
  const Csv summary = ReadCsv(out / "summary.csv");
  ASSERT_EQ(summary.rows.size(), 2u);
  EXPECT_LT(std::stod(summary.At(0, "play_max_deg")) - std::stod(summary.At(0, "play_min_deg")),
            std::stod(summary.At(1, "play_max_deg")) - std::stod(summary.At(1, "play_min_deg")));
  const ScenarioConfig base = LoadScene("servo_pid_teeth.yaml");
  StudyOptions o;
  o.quantity = StudyQuantity::kGrade;
  const std::vector<std::string> keys = ValueOverrides(o, base, 10);
  const models::GearSpec& motor = base.servo().train.motor_gear;
  const Iso1328Tolerances t = Iso1328(10, motor.module_m, 2.0 * motor.reference_radius_m());
  for (const std::string& expected :
       {std::string("plant.gears.motor.accuracy_grade=10"),
        std::string("plant.gears.load.accuracy_grade=10"),
        fmt::format("plant.gears.load.runout_mm={}", MToMm(t.runout_m)),
        fmt::format("plant.gears.motor.pitch_deviation_mm={}", MToMm(t.single_pitch_m))}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), expected), keys.end()) << expected;
  }
  const Csv tolerance = ReadCsv(out / "tolerance.csv");
  ASSERT_EQ(tolerance.rows.size(), 1u);
  EXPECT_EQ(tolerance.At(0, "largest_accuracy_grade"), "10");
  EXPECT_EQ(tolerance.At(0, "above_all_swept"), "true");
  // Within a tip corner's landing in Bullet (tooth_contact_test: 1.5e-5 rad).
  EXPECT_NEAR(std::stod(tolerance.At(0, "probed_play_deg")), std::stod(tolerance.At(0, "play_deg")),
              RadToDeg(1.5e-5));
  const double run = std::stod(tolerance.At(0, "confirmed_pp_deg"));
  const double predicted = std::stod(tolerance.At(0, "predicted_pp_deg"));
  ASSERT_GT(run, 0.0);
  EXPECT_NEAR(run, predicted, kToleranceAgreement * predicted);
  EXPECT_EQ(tolerance.At(0, "prediction_confirmed"), "true");
}

// The set point along the revolution, each point run in Bullet and kicked: the cycle there is the
// map's at the play there (the loosest and the tightest places of the load's runout), within 1 %.
TEST(WheelErrorsStudyTest, TheSetPointMovesTheCycleWithThePlayThere) {
  const testing::ScratchDir scratch;
  const fs::path out = scratch / "set_point";
  const int code =
      Study(scratch,
            fmt::format("scenes/servo_pid_teeth.yaml --set-point-deg 180:360:180 --set {}",
                        kLoadRunout.front()),
            out);
  ASSERT_TRUE(code == 0 || code == 1) << testing::ReadFile(scratch / "stdout.txt");
  const Csv summary = ReadCsv(out / "summary.csv");
  ASSERT_EQ(summary.rows.size(), 2u);
  const ScenarioConfig teeth = LoadScene("servo_pid_teeth.yaml", kLoadRunout);
  for (std::size_t i = 0; i < 2; ++i) {
    const double set_point = std::stod(summary.At(i, "set_point_deg"));
    const ScenarioConfig at = AtSetPoint(teeth, DegToRad(set_point));
    EXPECT_NEAR(std::stod(summary.At(i, "play_deg")), RadToDeg(RestPlayOf(at).play_rad), 1e-12);
    const double predicted = LargestPp_deg(at);
    const double kicked = std::stod(summary.At(i, "kicked_cycle_pp_deg"));
    EXPECT_NEAR(kicked, predicted, kToleranceAgreement * predicted) << set_point;
  }
  EXPECT_LT(std::stod(summary.At(0, "play_deg")), std::stod(summary.At(1, "play_deg")));
}

// What the error and set-point sweeps refuse, each naming its flag; nothing is written.
TEST(WheelErrorsStudyTest, BadChoicesFailCleanly) {
  const testing::ScratchDir scratch;
  const std::map<std::string, std::string> refused = {
      {"scenes/servo_pid_teeth.yaml --grade 5.5:6.5:1", "--grade"},
      {"scenes/servo_pid_teeth.yaml --grade 0:2:1", "--grade"},
      {"scenes/servo_pid_teeth.yaml --set-point-deg 0:90:90 --max-cycle-deg 1", "--max-cycle-deg"},
      {"scenes/servo_pid_teeth.yaml --runout-mm 0:0.02:0.02 --wheels sensor", "--wheels"},
      {"scenes/servo_pid_teeth.yaml --play-deg 0:1:1 --wheels load", "--wheels"},
      {"scenes/servo_pid_backlash.yaml --runout-mm 0:0.02:0.02", "plant.meshes.motor_load.law"},
      {"scenes/servo_pid_teeth.yaml --set-point-deg 0:90:90 --set reference.type=sine "
       "--set reference.frequency_Hz=1",
       "reference.type"}};
  for (const auto& [args, flag] : refused) {
    const fs::path out = scratch / "refused";
    EXPECT_EQ(Study(scratch, args, out), 2) << args;
    EXPECT_NE(testing::ReadFile(scratch / "stdout.txt").find(flag), std::string::npos)
        << args << ": " << testing::ReadFile(scratch / "stdout.txt");
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

}  // namespace
}  // namespace gearsim::sim
