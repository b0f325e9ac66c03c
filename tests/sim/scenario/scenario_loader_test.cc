#include "sim/scenario/scenario_loader.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <complex>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sim/core/errors.h"
#include "sim/core/files.h"
#include "sim/core/gear_errors.h"
#include "sim/core/units.h"
#include "sim/scenario/scenario_record.h"
#include "sim/scenario/schema.h"
#include "tests/support/files.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

// Each file in tests/data/bad/ starts with "# expect: <message>", "{file}" standing for its path
// (and optionally "# set: key=value" lines). Loading must throw ConfigError with exactly that.
TEST(ScenarioLoaderTest, EveryMalformedFileGivesItsExactMessage) {
  const std::filesystem::path folder = "tests/data/bad";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const std::string path = (folder / entry.path().filename()).string();
    std::istringstream text(testing::ReadFile(path));
    std::string expected;
    std::vector<std::string> sets;
    for (std::string line; std::getline(text, line) && line.rfind("# ", 0) == 0;) {
      if (line.rfind("# expect: ", 0) == 0) expected = line.substr(10);
      if (line.rfind("# set: ", 0) == 0) sets.push_back(line.substr(7));
    }
    ASSERT_FALSE(expected.empty()) << path << " has no '# expect:' line";
    for (auto at = expected.find("{file}"); at != std::string::npos; at = expected.find("{file}")) {
      expected.replace(at, 6, path);
    }
    try {
      LoadScenario(path, sets);
      ADD_FAILURE() << path << " loaded without error";
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), expected) << path;
    }
  }
  EXPECT_GE(files, 10);
}

// Units at the edge: degrees and millimetres in the file, SI in the config.
TEST(ScenarioLoaderTest, ConvertsEdgeUnitsToSi) {
  const ScenarioConfig c = testing::LoadScene("servo_pid_backlash.yaml");
  EXPECT_DOUBLE_EQ(c.servo().train.motor_load.backlash_rad, DegToRad(1.0));
  EXPECT_DOUBLE_EQ(c.reference.step_size(), DegToRad(50.0));
  EXPECT_DOUBLE_EQ(c.servo().train.load_gear.module_m, 0.5e-3);
  EXPECT_EQ(c.time.substeps, 10);
  EXPECT_EQ(c.servo().disturbance.volts, 0.5);
}

// servo_pid_backlash.yaml extends servo_pid.yaml: the same scenario but for its own keys.
TEST(ScenarioLoaderTest, ExtendsMergesOverTheBaseScene) {
  const ScenarioConfig base = testing::LoadScene("servo_pid.yaml");
  const ScenarioConfig derived = testing::LoadScene("servo_pid_backlash.yaml");
  EXPECT_EQ(derived.name, "servo_pid_backlash");
  EXPECT_DOUBLE_EQ(derived.servo().train.motor_load.backlash_rad, DegToRad(1.0));
  EXPECT_EQ(base.servo().train.motor_load.backlash_rad, 0.0);
  EXPECT_EQ(derived.controller.pid.kp, base.controller.pid.kp);
  EXPECT_EQ(derived.controller.pid.back_calculation_gain,
            base.controller.pid.back_calculation_gain);
  EXPECT_EQ(derived.servo().train.load_sensor.backlash_rad, 0.0);  // merged, not replaced
  EXPECT_EQ(derived.servo().disturbance.volts, 0.5);
  EXPECT_FALSE((*derived.resolved_tree)["extends"]);
}

// A list of blocks is their series connection: C2 written as integrator, double lead, double lag
// equals C2 in one time-constant block.
TEST(ScenarioLoaderTest, BlockListIsTheSeriesProduct) {
  const ScenarioConfig one = testing::LoadScene("maglev_cascade.yaml");
  const ScenarioConfig series = testing::LoadScene(
      "maglev_cascade.yaml",
      {"controller.outer=[{gain: 4200, integrators: 1}, {zeros_rad_s: [60, 60]}, "
       "{poles_rad_s: [3300, 3300]}]"});
  for (double w : {1.0, 60.0, 1000.0, 5000.0}) {
    const std::complex<double> s(0.0, w);
    const auto a = one.controller.outer.At(s), b = series.controller.outer.At(s);
    EXPECT_NEAR(std::abs(a - b), 0.0, 1e-12 * std::abs(a)) << w;
  }
}

TEST(ScenarioLoaderTest, SetOverridesAnyKeyWithTheSameValidation) {
  const ScenarioConfig c = testing::LoadScene(
      "servo_pid.yaml", {"plant.meshes.motor_load.backlash_deg=2", "controller.kp=3.5"});
  EXPECT_DOUBLE_EQ(c.servo().train.motor_load.backlash_rad, DegToRad(2.0));
  EXPECT_EQ(c.controller.pid.kp, 3.5);
  try {
    testing::LoadScene("servo_pid.yaml", {"plant.meshes.motor_load.backlash_deg=-1"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "--set plant.meshes.motor_load.backlash_deg=-1: "
                 "plant.meshes.motor_load.backlash_deg: must be in [0, 30], got -1");
  }
  try {
    testing::LoadScene("servo_pid.yaml", {"plant.meshes.motor_load.backlash_mm=1"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--set plant.meshes.motor_load.backlash_mm=1: plant.meshes.motor_load.backlash_mm: "
              "unknown key; expected one of backlash_deg, backlash_rad, centre_distance_error_m, "
              "centre_distance_error_mm, damper, damping_Nm_s_per_rad, law, "
              "restitution, stiffness_Nm_per_rad, tooth_damping_ratio, tooth_friction, "
              "tooth_stiffness, tooth_stiffness_N_per_mm_um");
  }
}

// Every key the loader accepts is in the schema, whose tables scenes/README.md shows (the ctest
// KeyTables holds the two together), and every key of the schema is one the loader reads.
TEST(ScenarioLoaderTest, EveryAcceptedKeyIsInTheSchema) {
  std::set<std::string> keys;
  const std::vector<std::vector<std::string>> variants = {
      {},
      {"reference={type: steps, steps: [{time_s: 1, value_deg: 10}]}"},
      {"reference={type: sine, amplitude_deg: 5, offset_deg: 1, frequency_Hz: 1}"},
      {"plant.meshes.motor_load.law=elastic", "plant.meshes.motor_load.stiffness_Nm_per_rad=10"},
      {"render={camera: front, eye_m: [0, 0, 0.1], target_m: [0, 0, 0], field_of_view_deg: 30}"},
  };
  for (const auto& sets : variants) {
    const std::string scene = testing::ScenePath("servo_pid_backlash.yaml");
    LoadScenarioText(testing::ReadFile(scene), scene, sets, &keys);
  }
  const std::vector<std::vector<std::string>> maglev_variants = {
      {},
      {"controller={type: transfer_function, tf: {num: [1, 2], den: [1, 3]}}",
       "plant.initial={gap_mm: 300, speed_m_s: 0, current_A: 0.1}"},
      {"controller={type: transfer_function, tf: {zeros: [-2], poles: [-3], gain: 2}}"},
  };
  for (const auto& sets : maglev_variants) {
    const std::string scene = testing::ScenePath("maglev_cascade.yaml");
    LoadScenarioText(testing::ReadFile(scene), scene, sets, &keys);
  }
  const std::vector<std::vector<std::string>> state_feedback_variants = {
      {"controller={type: state_feedback, gain: [3, 0.1], reference_gain: 3, estimator: {type: "
       "observer, poles_re: [-100, -100], poles_im: [100, -100]}}"},
      {"controller={type: integral_state_feedback, gain: [3, 0.1], integral_gain: 20, "
       "anti_windup: none, estimator: {type: filtered_derivative, derivative_filter_s: 0.002}}"},
  };
  for (const auto& sets : state_feedback_variants) {
    const std::string scene = testing::ScenePath("servo_feedforward.yaml");
    LoadScenarioText(testing::ReadFile(scene), scene, sets, &keys);
  }
  for (const auto& entry : std::filesystem::directory_iterator(testing::ScenePath(""))) {
    if (entry.path().extension() != ".yaml") continue;
    LoadScenarioText(testing::ReadFile(entry.path().string()), entry.path().string(), {}, &keys);
  }
  // The schema lists every key the loader reads, and the loader reads every key it lists.
  for (const std::string& key : keys) {
    EXPECT_NE(RowOf(key), nullptr) << key << " is not in the schema (sim/scenario/schema.cc)";
  }
  std::set<std::string> listed;
  for (const KeyRow& row : SchemaRows()) {
    for (std::string_view name : row.keys) {
      listed.insert(std::string(name));
      // A block of a series list (controller.tf[].gain) is listed as its section's key.
      const bool read = keys.count(std::string(name)) > 0 ||
                        std::any_of(keys.begin(), keys.end(),
                                    [&](const std::string& key) { return RowOf(key) == &row; });
      EXPECT_TRUE(read) << name << " is in the schema but the loader never reads it";
    }
  }
  EXPECT_GT(keys.size(), 50u);
}

}  // namespace
}  // namespace gearsim::sim

namespace gearsim::sim {
namespace {

std::string LoadError(const std::string& path) {
  try {
    LoadScenario(path, {});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(loaded)";
}

// Only regular files of at most 4 MiB are read, as scenes, sweeps and extends targets: a FIFO
// or a device would be read forever (and a FIFO with no writer would block on open), a folder
// is not a file.
TEST(ScenarioLoaderTest, ReadsOnlyRegularFilesOfBoundedSize) {
  const testing::ScratchDir scratch;
  const std::string fifo = (scratch / "fifo.yaml").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string large = (scratch / "large.yaml").string();
  {
    std::ofstream out(large, std::ios::binary);
    out << "name: x\n" << std::string(kMaxInputFileBytes, '#');
  }
  const std::string not_regular = "is not a regular file (a FIFO, a device or a folder)";
  EXPECT_EQ(LoadError(fifo), fifo + ": (file): the scenario file " + not_regular);
  EXPECT_EQ(LoadError("/dev/zero"), "/dev/zero: (file): the scenario file " + not_regular);
  EXPECT_EQ(LoadError(scratch.path().string()),
            scratch.path().string() + ": (file): the scenario file " + not_regular);
  EXPECT_EQ(LoadError(large), large +
                                  ": (file): the scenario file is larger than the 4 MiB that input "
                                  "files may have");
  EXPECT_EQ(LoadError((scratch / "missing.yaml").string()),
            (scratch / "missing.yaml").string() + ": (file): the scenario file cannot be opened");
  // The same for a base scene named by extends, with the place of the extends key.
  const std::string scene = (scratch / "scene.yaml").string();
  {
    std::ofstream out(scene);
    out << "name: x\nextends: /dev/zero\n";
  }
  EXPECT_EQ(LoadError(scene), scene + ":2:10: extends: '/dev/zero' " + not_regular);
}

// A wheel's accuracy grade sets its runout and its pitch deviations' limit from ISO 1328-1
// (gear_errors.h), explicit keys override it, and the recorded scenario, loaded again, makes the
// same wheel: the same runout, phase and teeth in the same places.
TEST(ScenarioLoaderTest, AnAccuracyGradeMakesTheWheelAndItsRecordMakesItAgain) {
  const std::string scene = std::string(GEARSIM_SOURCE_DIR) + "/scenes/servo_pid_teeth.yaml";
  const ScenarioConfig graded = LoadScenario(
      scene, {"plant.gears.load.accuracy_grade=7", "plant.gears.load.error_seed=5",
              "plant.gears.motor.runout_mm=0.004", "plant.gears.motor.runout_phase_deg=90"});
  const models::GearSpec& load = graded.servo().train.load_gear;
  const Iso1328Tolerances seven = Iso1328(7, load.module_m, 2 * load.reference_radius_m());
  EXPECT_EQ(load.accuracy_grade, 7);
  EXPECT_EQ(load.runout_m, seven.runout_m);
  EXPECT_EQ(load.pitch_deviation_m, seven.single_pitch_m);
  EXPECT_EQ(load.tooth_position_m, PitchPattern(load.teeth, seven.single_pitch_m, 5));
  const models::GearSpec& motor = graded.servo().train.motor_gear;
  EXPECT_DOUBLE_EQ(motor.runout_m, 4e-6);
  EXPECT_DOUBLE_EQ(motor.runout_phase_rad, DegToRad(90.0));
  EXPECT_TRUE(motor.tooth_position_m.empty());
  const ScenarioConfig again = LoadScenarioText(RecordScenario(graded), "(record)");
  EXPECT_EQ(again.servo().train.load_gear.tooth_position_m, load.tooth_position_m);
  EXPECT_EQ(again.servo().train.load_gear.runout_m, load.runout_m);
  EXPECT_EQ(again.servo().train.motor_gear.runout_phase_rad, motor.runout_phase_rad);
  // Exact wheels are recorded as before the errors existed.
  EXPECT_EQ(RecordScenario(LoadScenario(scene)).find("runout"), std::string::npos);
}

// Compliant teeth and flank friction: what the keys give, and the record gives it again; rigid
// teeth without friction are recorded as before the keys existed.
TEST(ScenarioLoaderTest, ToothCompliantAndFrictionKeysAndTheirRecord) {
  const std::string scene = std::string(GEARSIM_SOURCE_DIR) + "/scenes/servo_pid_teeth.yaml";
  const ScenarioConfig iso =
      LoadScenario(scene, {"plant.meshes.motor_load.tooth_stiffness=iso6336",
                           "plant.meshes.motor_load.tooth_damping_ratio=0.05",
                           "plant.meshes.motor_load.tooth_friction=0.08",
                           "plant.gears.load.youngs_modulus_GPa=3"});
  const models::MeshSpec& mesh = iso.servo().train.motor_load;
  EXPECT_EQ(mesh.tooth_stiffness, models::ToothStiffness::kIso6336);
  EXPECT_EQ(mesh.tooth_damping_ratio, 0.05);
  EXPECT_EQ(mesh.tooth_friction, 0.08);
  EXPECT_EQ(iso.servo().train.load_gear.youngs_modulus_Pa, 3e9);
  const ScenarioConfig again = LoadScenarioText(RecordScenario(iso), "(record)");
  const models::MeshSpec& mesh_again = again.servo().train.motor_load;
  EXPECT_EQ(mesh_again.tooth_stiffness, mesh.tooth_stiffness);
  EXPECT_EQ(mesh_again.tooth_damping_ratio, mesh.tooth_damping_ratio);
  EXPECT_EQ(mesh_again.tooth_friction, mesh.tooth_friction);
  EXPECT_EQ(again.servo().train.load_gear.youngs_modulus_Pa, 3e9);
  const ScenarioConfig given =
      LoadScenario(scene, {"plant.meshes.motor_load.tooth_stiffness_N_per_mm_um=14.5"});
  EXPECT_EQ(given.servo().train.motor_load.tooth_stiffness, models::ToothStiffness::kGiven);
  EXPECT_EQ(LoadScenarioText(RecordScenario(given), "(record)")
                .servo()
                .train.motor_load.tooth_single_stiffness_N_per_mm_um,
            14.5);
  const std::string rigid = RecordScenario(LoadScenario(scene));
  for (const char* key : {"tooth_stiffness", "tooth_damping_ratio", "tooth_friction"}) {
    EXPECT_EQ(rigid.find(key), std::string::npos) << key;
  }
  EXPECT_EQ(rigid.find("youngs"), std::string::npos);
}

}  // namespace
}  // namespace gearsim::sim
