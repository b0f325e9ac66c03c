// A corpus of hostile inputs, generated here: every numeric key of the three kinds of scene given
// each of ten hostile values (in a file and through --set), malformed YAML of every kind the
// review found, hostile sweep files and command lines. Each input is refused with a
// ConfigError that points at a file's line and column (or at the --set or option it came from),
// or it runs sanely: a finished run with finite metrics, or a SimulationError naming a time and a
// signal. Nothing may crash or hang (ctest's timeout; the sanitizer job runs this too).

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sim/batch/sweep.h"
#include "sim/core/errors.h"
#include "sim/run/run_outputs.h"
#include "sim/run/run_scenario.h"
#include "sim/scenario/scenario_loader.h"
#include "sim/scenario/scenario_record.h"
#include "tests/support/files.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;

// What the corpus did, for the summary line each test prints.
struct Tally {
  int inputs = 0, refused = 0, ran = 0, diverged = 0;
  void Print(const char* what) const {
    std::printf("%s: %d inputs, %d refused, %d ran, %d diverged\n", what, inputs, refused, ran,
                diverged);
  }
};

// file:line:col, or the --set it came from, then the key.
// (By hand: GCC 12's std::regex trips -Wmaybe-uninitialized under the sanitizers.)
bool Digits(const std::string& text, std::size_t& at) {
  const std::size_t start = at;
  while (at < text.size() && std::isdigit(static_cast<unsigned char>(text[at]))) ++at;
  return at > start;
}

// "FILE.yaml:LINE:COL: KEY: PROBLEM" or "--set K=V: KEY: PROBLEM", KEY without a colon.
bool Located(const std::string& what) {
  std::size_t at = 0;
  if (what.rfind("--set ", 0) == 0) {
    at = what.find(": ");
    if (at == std::string::npos) return false;
  } else {
    at = what.find(".yaml:");
    if (at == std::string::npos || what.substr(0, at).find(':') != std::string::npos) return false;
    at += 6;
    if (!Digits(what, at) || at >= what.size() || what[at++] != ':' || !Digits(what, at)) {
      return false;
    }
    if (what.compare(at, 2, ": ") != 0) return false;
  }
  const std::size_t key = at + 2, end = what.find(": ", key);
  return end != std::string::npos && end > key &&
         what.substr(key, end - key).find(':') == std::string::npos && end + 2 < what.size();
}

// "t = SECONDS s: SIGNAL: PROBLEM"
bool TimedAndNamed(const std::string& what) {
  std::size_t at = 4;
  if (what.rfind("t = ", 0) != 0 || !Digits(what, at) || what.compare(at, 1, ".") != 0) {
    return false;
  }
  ++at;
  return Digits(what, at) && what.compare(at, 4, " s: ") == 0 &&
         what.find(": ", at + 4) != std::string::npos;
}

// Loads (and, when accepted, runs) one input; any failure is reported against `label`.
void Judge(const std::string& label, const std::function<ScenarioConfig()>& load, Tally& tally) {
  ++tally.inputs;
  ScenarioConfig config;
  try {
    config = load();
  } catch (const ConfigError& e) {
    ++tally.refused;
    EXPECT_TRUE(Located(e.what())) << label << "\n  " << e.what();
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << label << ": not a ConfigError: " << e.what();
    return;
  }
  // What it records is what it loaded: the record loads back to the same record.
  const std::string record = RecordScenario(config);
  EXPECT_EQ(RecordScenario(LoadScenarioText(record, "recorded.yaml")), record) << label;
  try {
    const RunResult result = RunScenario(config);
    ++tally.ran;
    const nlohmann::json m = MetricsJson(config, result);
    for (const char* key : {"iae", "ise", "itae", "control_energy_V2_s", "overshoot_pct"}) {
      EXPECT_TRUE(m[key].is_number() || m[key] == "overflow") << label << ": " << key;
      if (m[key].is_number()) {
        EXPECT_TRUE(std::isfinite(m[key].get<double>())) << label;
      }
    }
  } catch (const SimulationError& e) {
    ++tally.diverged;
    EXPECT_TRUE(TimedAndNamed(e.what())) << label << "\n  " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << label << ": the run threw " << e.what();
  }
}

// A short run of each kind of scene, so that accepted inputs cost milliseconds: the base file
// and the keys that shorten it.
struct Base {
  const char* scene;
  const char* shorten;  // YAML merged first, then the hostile key
  std::vector<const char*> keys;
};

const Base kBases[] = {
    {"servo_pid.yaml",
     "simulation: {duration_s: 0.3}\nreference: {time_s: 0.1}\n"
     "metrics: {steady_state_window_s: 0.1}",
     {"plant.motor.resistance_ohm",
      "plant.motor.inductance_H",
      "plant.motor.torque_constant_Nm_per_A",
      "plant.motor.rotor_inertia_kg_m2",
      "plant.motor.friction_Nm_s_per_rad",
      "plant.gearhead.ratio",
      "plant.gearhead.backlash_deg",
      "plant.gears.motor.teeth",
      "plant.gears.load.teeth",
      "plant.gears.sensor.teeth",
      "plant.gears.load.module_mm",
      "plant.gears.load.face_width_mm",
      "plant.gears.load.mass_kg",
      "plant.gears.sensor.inertia_kg_m2",
      "plant.load_inertia_kg_m2",
      "plant.load_friction_Nm_s_per_rad",
      "plant.meshes.motor_load.backlash_deg",
      "plant.meshes.motor_load.restitution",
      "plant.meshes.load_sensor.damping_Nm_s_per_rad",
      "plant.sensor.gain_V_per_rad",
      "plant.sensor.adc_bits",
      "plant.sensor.adc_range_V",
      "plant.sensor.noise_std_V",
      "plant.sensor.seed",
      "plant.amplifier.limit_V",
      "plant.solver_iterations",
      "plant.load_kick.time_s",
      "plant.load_kick.speed_deg_s",
      "plant.model_error.a_scale",
      "simulation.duration_s",
      "simulation.physics_step_s",
      "simulation.control_period_s",
      "simulation.max_physics_steps",
      "reference.time_s",
      "reference.amplitude_deg",
      "disturbance.volts",
      "disturbance.start_s",
      "controller.kp",
      "controller.ki",
      "controller.kd",
      "controller.derivative_filter_s",
      "controller.back_calculation_gain",
      "metrics.steady_state_window_s",
      "metrics.late_window_s",
      "metrics.settling_band_pct",
      "metrics.specs.settling_time_s",
      "metrics.specs.overshoot_pct",
      "render.field_of_view_deg"}},
    {"maglev_cascade.yaml",
     "simulation: {duration_s: 0.05}\nreference: {time_s: 0.02}\n"
     "metrics: {steady_state_window_s: 0.02}",
     {"plant.mass_kg",           "plant.inductance_H",      "plant.alpha_H",
      "plant.resistance_ohm",    "plant.beta_ohm",          "plant.force_constant_N_m2_per_A2",
      "plant.damping_N_s_per_m", "plant.gravity_m_s2",      "plant.nominal_voltage_V",
      "plant.ball_radius_mm",    "plant.floor_gap_mm",      "plant.min_gap_mm",
      "plant.restitution",       "plant.amplifier.min_V",   "plant.amplifier.max_V",
      "plant.sensor.level_mm",   "plant.initial.offset_mm", "plant.initial.speed_m_s",
      "plant.initial.current_A", "controller.prewarp_Hz",   "controller.inner.gain",
      "controller.outer.gain",   "reference.amplitude_mm",  "simulation.control_period_s"}},
    {"servo_feedforward.yaml",
     "simulation: {duration_s: 0.3}\nreference: {time_s: 0.1}\n"
     "metrics: {steady_state_window_s: 0.1}",
     {"controller.design.settling_time_s", "controller.design.damping",
      "controller.estimator.speedup", "controller.estimator.derivative_filter_s",
      "controller.estimator.poles_re", "plant.model_error.a_scale"}},
};

const char* const kHostileValues[] = {"-1",   "0",     "2.5", "1e-300", "1e300",
                                      ".nan", "-.inf", "abc", "[1, 2]", "{a: 1}"};

// The base's tree with `key` set to the YAML `value`, as a file that extends the shipped scene.
std::string HostileScene(const Base& base, const std::string& key, const std::string& value) {
  YAML::Node root = YAML::Load(base.shorten);
  root["extends"] = testing::ScenePath(base.scene);
  YAML::Node node = root;
  std::size_t start = 0;
  for (std::size_t dot; (dot = key.find('.', start)) != std::string::npos; start = dot + 1) {
    YAML::Node child = node[key.substr(start, dot - start)];
    node.reset(child);
  }
  node[key.substr(start)] = YAML::Load(value);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

TEST(HostileCorpusTest, EveryNumericKeyWithEveryHostileValue) {
  const testing::ScratchDir scratch;
  Tally files, sets;
  int n = 0;
  for (const Base& base : kBases) {
    for (const char* key : base.keys) {
      for (const char* value : kHostileValues) {
        const fs::path path = scratch / fmt::format("hostile_{:04}.yaml", n++);
        std::ofstream(path) << HostileScene(base, key, value);
        Judge(
            fmt::format("{} = {} (in {})", key, value, path.string()),
            [&] { return LoadScenario(path.string()); }, files);
      }
      // The same through --set on the shipped scene, the run shortened the same way.
      for (const char* value : {"-1", ".nan", "abc", "1e300"}) {
        const YAML::Node shorten = YAML::Load(base.shorten);
        std::vector<std::string> overrides;
        for (const auto& section : shorten) {
          for (const auto& entry : section.second) {
            overrides.push_back(fmt::format("{}.{}={}", section.first.Scalar(),
                                            entry.first.Scalar(), entry.second.Scalar()));
          }
        }
        overrides.push_back(fmt::format("{}={}", key, value));
        Judge(
            fmt::format("--set {}={} on {}", key, value, base.scene),
            [&] { return testing::LoadScene(base.scene, overrides); }, sets);
      }
    }
  }
  files.Print("hostile values in files");
  sets.Print("hostile values through --set");
  EXPECT_GE(files.inputs + sets.inputs, 300);
  EXPECT_GT(files.refused, files.inputs / 2);  // the corpus is hostile, not a list of valid runs
  EXPECT_GT(files.ran, 0);                     // and yet not every value is out of range
}

// Malformed YAML of every kind: structure, encoding, aliases, size, extends chains, forms.
// Each is a complete file; `{scenes}` stands for the shipped scenes' folder, `{self}` for the
// file itself, `{dir}` for the scratch folder.
std::vector<std::pair<std::string, std::string>> MalformedFiles() {
  const std::string servo = "plant: {type: servo}\nreference: {type: step, amplitude_deg: 10}\n";
  const std::string pid = "controller: {type: pid, kp: 10}\n";
  std::string deep = servo + pid + "name: ";
  for (int i = 0; i < 100; ++i) deep += "[";
  for (int i = 0; i < 100; ++i) deep += "]";
  std::string laughs = servo + pid + "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    laughs += fmt::format(
        "a{0}: &a{0} [*a{1}, *a{1}, *a{1}, *a{1}, *a{1}, *a{1}, *a{1}, *a{1}, "
        "*a{1}, *a{1}]\n",
        i, i - 1);
  }
  std::string long_list =
      "plant: {type: maglev}\nreference: {type: step, amplitude_mm: 0.01}\n"
      "controller: {type: transfer_function, tf: {num: [1], den: [";
  for (int i = 0; i < 100000; ++i) long_list += "1, ";
  long_list += "1]}}\n";
  std::string steps = "plant: {type: servo}\nreference:\n  type: steps\n  steps:\n";
  for (int i = 0; i < 10001; ++i) steps += fmt::format("    - {{time_s: {}, value_deg: 1}}\n", i);
  const std::string tf = "plant: {type: maglev}\nreference: {type: step, amplitude_mm: 0.01}\n";
  return {
      {"empty", ""},
      {"comments only", "# nothing here\n"},
      {"a list at the top", "- plant\n- reference\n"},
      {"a scalar at the top", "hello\n"},
      {"plant is a number", "plant: 5\n"},
      {"plant is a list", "plant: [1, 2]\n" + pid},
      {"unknown top key", servo + pid + "plants: {}\n"},
      {"duplicate top key", servo + pid + "plant: {type: servo}\n"},
      {"duplicate nested key", "plant:\n  type: servo\n  type: maglev\n"},
      {"duplicate in a flow map", servo + "controller: {type: pid, kp: 1, kp: 1000}\n"},
      {"second document", servo + pid + "---\nname: b\n"},
      {"alias cycle", servo + "controller: &c {type: pid, kp: 1, x: *c}\n"},
      {"undefined alias", servo + "controller: *nothing\n"},
      {"aliases expanding to 10^9 nodes", laughs},
      {"100 levels of nesting", deep},
      {"a list of 100001 coefficients", long_list},
      {"10001 reference steps", steps},
      {"invalid UTF-8 in a name", servo + pid + "name: \"caf\xe9\"\n"},
      {"a control character", servo + pid +
                                  "name: a\x01"
                                  "b\n"},
      {"a NUL byte", servo + pid + std::string("name: a\0b\n", 10)},
      {"tab indentation", "plant:\n\ttype: servo\n"},
      {"unterminated quote", servo + pid + "name: \"open\n"},
      {"unterminated flow map", servo + "controller: {type: pid, kp: 1\n"},
      {"a key that is a list", servo + pid + "? [a, b]\n: 1\n"},
      {"a key of 100000 characters", servo + pid + std::string(100000, 'k') + ": 1\n"},
      {"extends a missing file", "extends: nowhere.yaml\n"},
      {"extends itself", "extends: {self}\n" + servo + pid},
      {"extends a folder", "extends: {dir}\n"},
      {"extends /dev/zero", "extends: /dev/zero\n"},
      {"extends with a number", "extends: 5\n"},
      {"unknown controller type", servo + "controller: {type: fuzzy}\n"},
      {"a PID without kp", servo + "controller: {type: pid}\n"},
      {"a step without amplitude", "plant: {type: servo}\nreference: {type: step}\n" + pid},
      {"unknown plant type",
       "plant: {type: rocket}\nreference: {type: step, amplitude_deg: 1}\n" + pid},
      {"a servo key on the maglev", "plant: {type: maglev, gearhead: {ratio: 2}}\n" + pid},
      {"both units",
       "plant: {type: servo}\nreference: {type: step, amplitude_deg: 1, "
       "amplitude_rad: 1}\n" +
           pid},
      {"the maglev's unit on the servo",
       "plant: {type: servo}\nreference: {type: step, amplitude_mm: 1}\n" + pid},
      {"an empty numerator",
       tf + "controller: {type: transfer_function, tf: {num: [], den: [1]}}\n"},
      {"a zero denominator",
       tf + "controller: {type: transfer_function, tf: {num: [1], den: [0]}}\n"},
      {"an empty series", tf + "controller: {type: transfer_function, tf: []}\n"},
      {"an improper block", tf + "controller: {type: transfer_function, tf: {num: [1, 0, 0], "
                                 "den: [1, 1]}}\n"},
      {"order 13", tf + "controller: {type: transfer_function, tf: {zeros: [], poles: [-1, -1, -1, "
                        "-1, -1, -1, -1, -1, -1, -1, -1, -1, -1]}}\n"},
      {"a series of order 14",
       tf + "controller: {type: transfer_function, tf: [{poles: [-1, -1, "
            "-1, -1, -1, -1, -1]}, {poles: [-2, -2, -2, -2, -2, -2, -2]}]}\n"},
      {"the time-constant form with 4 integrators",
       tf + "controller: {type: transfer_function, tf: {gain: 1, integrators: 4}}\n"},
      {"two forms at once", tf + "controller: {type: transfer_function, tf: {num: [1], den: [1], "
                                 "zeros: []}}\n"},
      {"a prewarp at Nyquist",
       tf + "simulation: {control_period_s: 1.0e-4, physics_step_s: "
            "1.0e-5, duration_s: 0.2}\ncontroller: {type: transfer_function, "
            "tf: {gain: -20}, prewarp_Hz: 5000}\n"},
      {"a state-feedback gain of the wrong size",
       servo + "controller: {type: state_feedback, gain: [1, 2, 3]}\n"},
      {"design and gain", servo + "controller: {type: state_feedback, gain: [1, 2], design: "
                                  "{settling_time_s: 0.1}}\n"},
      {"steps out of order",
       "plant: {type: servo}\nreference: {type: steps, steps: [{time_s: 2, "
       "value_deg: 1}, {time_s: 1, value_deg: 2}]}\n" +
           pid},
      {"an integer too large", servo + pid +
                                   "plant: {type: servo, sensor: {adc_bits: "
                                   "99999999999999999999}}\n"},
      {"hexadecimal", servo + "controller: {type: pid, kp: 0x10}\n"},
      {"underscores in a number", servo + "controller: {type: pid, kp: 1_000}\n"},
      {"a run of 10^11 physics steps", servo + pid + "simulation: {duration_s: 1.0e+7}\n"},
      {"a 1e-9 s physics step", servo + pid +
                                    "simulation: {physics_step_s: 1.0e-9, "
                                    "control_period_s: 1.0e-3}\n"},
      {"a control period that is not a multiple of the step",
       servo + pid + "simulation: {physics_step_s: 3.0e-4, control_period_s: 1.0e-3}\n"},
      {"a control period longer than the run",
       servo + pid + "simulation: {duration_s: 0.5, control_period_s: 1}\n"},
      {"a step after the end",
       "plant: {type: servo}\nreference: {type: step, time_s: 9, "
       "amplitude_deg: 1}\n" +
           pid},
      {"a sine above the control rate",
       "plant: {type: servo}\nreference: {type: sine, "
       "amplitude_deg: 1, frequency_Hz: 5000}\n" +
           pid},
      {"a play of a whole turn", servo + pid +
                                     "plant: {type: servo, meshes: {motor_load: "
                                     "{backlash_deg: 360}}}\n"},
      {"a camera looking at itself", servo + pid +
                                         "render: {eye_m: [1, 1, 1], target_m: [1, 1, "
                                         "1]}\n"},
      {"the maglev's voltage outside its driver",
       tf + "controller: {type: transfer_function, tf: {gain: -20}}\nplant: {type: maglev, "
            "nominal_voltage_V: 20}\n"},
  };
}

TEST(HostileCorpusTest, MalformedFilesOfEveryKind) {
  const testing::ScratchDir scratch;
  Tally tally;
  int n = 0;
  for (auto [what, text] : MalformedFiles()) {
    const fs::path path = scratch / fmt::format("malformed_{:03}.yaml", n++);
    for (const auto& [mark, value] : {std::pair<std::string, std::string>{"{self}", path.string()},
                                      {"{dir}", scratch.path().string()}}) {
      for (auto at = text.find(mark); at != std::string::npos; at = text.find(mark)) {
        text.replace(at, mark.size(), value);
      }
    }
    std::ofstream(path, std::ios::binary) << text;
    Judge(
        fmt::format("{} ({})", what, path.string()), [&] { return LoadScenario(path.string()); },
        tally);
  }
  // A byte-order mark is allowed (YAML 1.2 says so): that file runs.
  std::ofstream(scratch / "bom.yaml", std::ios::binary)
      << "\xef\xbb\xbf"
      << "plant: {type: servo}\nreference: {type: step, time_s: 0.1, "
      << "amplitude_deg: 10}\ncontroller: {type: pid, kp: 10}\nsimulation: {duration_s: 0.3}\n"
      << "metrics: {steady_state_window_s: 0.1}\n";
  Judge(
      "a byte-order mark", [&] { return LoadScenario((scratch / "bom.yaml").string()); }, tally);
  tally.Print("malformed files");
  EXPECT_EQ(tally.refused, tally.inputs - 1);
  EXPECT_EQ(tally.ran, 1);
}

// Sweep files: every one refused at its line, before any point is built or run.
TEST(HostileCorpusTest, MalformedSweeps) {
  const testing::ScratchDir scratch;
  const std::string base = "base: " + testing::ScenePath("servo_pid.yaml") + "\n";
  const std::string axis = "axes:\n  - {key: controller.kp, values: [10, 12]}\n";
  const std::vector<std::pair<std::string, std::string>> sweeps = {
      {"empty", ""},
      {"no base", axis},
      {"a missing base", "base: nowhere.yaml\n" + axis},
      {"a folder as base", "base: " + scratch.path().string() + "\n" + axis},
      {"/dev/zero as base", "base: /dev/zero\n" + axis},
      {"no axes", base},
      {"axes not a list", base + "axes: 5\n"},
      {"an axis without key", base + "axes:\n  - {values: [1]}\n"},
      {"an unknown key", base + axis + "colour: red\n"},
      {"an unknown axis key", base + "axes:\n  - {key: controller.kp, values: [1], step: 2}\n"},
      {"no values", base + "axes:\n  - {key: controller.kp, values: []}\n"},
      {"a value that is text", base + "axes:\n  - {key: controller.kp, values: [1, fast]}\n"},
      {"a NaN value", base + "axes:\n  - {key: controller.kp, values: [.nan]}\n"},
      {"values and linspace", base + "axes:\n  - {key: controller.kp, values: [1], linspace: "
                                     "{start: 1, stop: 2, count: 2}}\n"},
      {"a count of 0", base + "axes:\n  - {key: controller.kp, linspace: {start: 1, stop: 2, "
                              "count: 0}}\n"},
      {"a count of 10^6", base + "axes:\n  - {key: controller.kp, linspace: {start: 1, stop: 2, "
                                 "count: 1000000}}\n"},
      {"a logspace from 0", base + "axes:\n  - {key: controller.kp, logspace: {start: 0, stop: 2, "
                                   "count: 3}}\n"},
      {"a zip of unequal lengths", base + "axes:\n  - zip:\n      - {key: controller.kp, values: "
                                          "[1, 2]}\n      - {key: controller.ki, values: [1]}\n"},
      {"two axes on one key", base + "axes:\n  - {key: controller.kp, values: [1]}\n  - {key: "
                                     "controller.kp, values: [2]}\n"},
      {"axes given twice", base + axis + axis},
      {"a key the base does not accept", base + "axes:\n  - {key: controller.kq, values: [1]}\n"},
      {"10^6 points", base + "axes:\n  - {key: controller.kp, linspace: {start: 1, stop: 2, "
                             "count: 1000}}\n  - {key: controller.ki, linspace: {start: 1, "
                             "stop: 2, count: 1000}}\n"},
      {"max_points 0", base + axis + "max_points: 0\n"},
      {"max_points below the sweep", base + axis + "max_points: 1\n"},
      {"no samples", base + "monte_carlo: {seed: 1, parameters: [{key: controller.kp, "
                            "distribution: uniform, low: 1, high: 2}]}\n"},
      {"10^7 samples", base + "monte_carlo: {samples: 10000000, parameters: [{key: controller.kp, "
                              "distribution: uniform, low: 1, high: 2}]}\n"},
      {"an unknown distribution", base + "monte_carlo: {samples: 2, parameters: [{key: "
                                         "controller.kp, distribution: cauchy}]}\n"},
      {"a second document", base + axis + "---\n" + axis},
      {"invalid UTF-8", base + axis + "name: \"\xff\"\n"},
      {"an alias cycle", base + "axes: &a [*a]\n"},
      // Fuzzing found it: yaml-cpp's LoadAll yields empty documents forever after a stray ','.
      {"a stray comma", "# a comment\n, values: [1]\n  - {key: controller.kp}\n"},
  };
  Tally tally;
  int n = 0;
  for (const auto& [what, text] : sweeps) {
    ++tally.inputs;
    const fs::path path = scratch / fmt::format("hostile_{:02}.sweep.yaml", n++);
    try {
      LoadSweepText(text, path.string());
      ADD_FAILURE() << what << " loaded";
    } catch (const ConfigError& e) {
      ++tally.refused;
      EXPECT_TRUE(Located(e.what())) << what << "\n  " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": not a ConfigError: " << e.what();
    }
  }
  tally.Print("malformed sweeps");
}

struct Cli {
  int exit_code = -1;
  std::string output;
};

Cli RunCli(const std::string& arguments) {
  Cli r;
  FILE* pipe = popen((std::string(GEARSIM_CLI) + " " + arguments + " 2>&1").c_str(), "r");
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) r.output += buffer;
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// One command line refused: exit 2, a message that names `named`, nothing written to `out`.
void ExpectRefused(const std::string& arguments, const std::string& named, const std::string& out,
                   Tally& tally) {
  ++tally.inputs;
  const Cli r = RunCli(arguments);
  EXPECT_EQ(r.exit_code, 2) << arguments << "\n" << r.output;
  if (r.exit_code == 2) ++tally.refused;
  EXPECT_NE(r.output.find(named), std::string::npos) << arguments << "\n" << r.output;
  EXPECT_FALSE(fs::exists(out)) << arguments << " wrote " << out;
  fs::remove_all(out);
}

// Command lines: each refused with exit 2 and a message that names the option or the file, and
// nothing written.
TEST(HostileCorpusTest, HostileCommandLines) {
  const testing::ScratchDir scratch;
  const std::string out = (scratch / "out").string();
  const std::string scene = testing::ScenePath("servo_pid.yaml");
  const std::string sweep = testing::ScenePath("lab_tables/pid.sweep.yaml");
  const std::string fifo = (scratch / "fifo.yaml").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::vector<std::pair<std::string, std::string>> lines = {
      {"batch " + sweep + " -j 0 --out " + out, "--jobs"},
      {"batch " + sweep + " -j -3 --out " + out, "-j"},
      {"batch " + sweep + " -j many --out " + out, "-j"},
      {"batch " + sweep + " --out ''", "--out"},
      {"batch " + sweep + " --shard 0/0 --out " + out, "--shard"},
      {"batch " + sweep + " --point-timeout -1 --out " + out, "--point-timeout"},
      {"run " + scene + " --out ''", "--out"},
      {"run " + scene + " --out " + out + " --video " + out + "/v.mp4 --slow-motion inf",
       "--slow-motion"},
      {"run " + scene + " --out " + out + " --video " + out + "/v.mp4 --slow-motion nan",
       "--slow-motion"},
      {"run " + scene + " --out " + out + " --video " + out + "/v.mp4 --slow-motion 1e6",
       "--slow-motion"},
      {"run " + scene + " --out " + out + " --video " + out + "/v.mp4 --slow-motion 1000",
       "--max-frames"},
      {"run " + scene + " --out " + out + " --video " + out + "/v.mp4 --max-frames 0",
       "--max-frames"},
      {"run " + scene + " --out " + out + " --video " + out + "/v.mp4 --fps 0", "--fps"},
      {"run " + scene + " --out " + out + " --video " + out + "/v.mp4 --size 0x0", "--size"},
      {"run " + scene + " --out " + out + " --video " + out + "/v.mp4 --size 641x480", "--size"},
      {"run " + scene + " --out " + out + " --video " + out + "/v.mp4 --crf 99", "--crf"},
      {"run " + scene + " --out " + out + " --video ''", "--video"},
      {"run " + scene + " --out " + out + " --camera sideways", "--camera"},
      {"run " + scene + " --out " + out + " --set controller.kp", "--set controller.kp"},
      {"run " + scene + " --out " + out + " --set controller.kq=1", "--set controller.kq=1"},
      {"run " + scene + " --out " + out + " --set 'controller={type: pid, kp: 1, kp: 1000}'",
       "given twice"},
      {"run " + scene + " --out " + out + " --set \"$(printf 'name=\\377')\"", "not UTF-8"},
      {"run " + scene + " --out " + out + " --set '=1'", "--set =1"},
      {"run " + scene + " --out " + out + " --frobnicate", "--frobnicate"},
      {"run " + fifo + " --out " + out, "not a regular file"},
      {"run /dev/zero --out " + out, "/dev/zero"},
      {"run " + scratch.path().string() + " --out " + out, scratch.path().string()},
      {"run " + (scratch / "missing.yaml").string() + " --out " + out, "missing.yaml"},
      {"analyze " + scene + " --bode ''", "--bode"},
      {"study backlash --seed -1 --out " + out, "--seed"},
      {"study backlash --play-deg 0:2:1e-9 --out " + out, "--play-deg"},
      {"study backlash --window-s -1 --out " + out, "--window-s"},
      {"study backlash --kick-deg-s nan --out " + out, "--kick-deg-s"},
      {"study backlash -j 0 --out " + out, "--jobs"},
  };
  Tally tally;
  for (const auto& [arguments, named] : lines) ExpectRefused(arguments, named, out, tally);
  tally.Print("hostile command lines");
}

// The numeric options of a command as its --help lists them ("  -j,--jobs INT:in [1, 1024]=2"):
// the option's long name and how many values it takes.
std::vector<std::pair<std::string, int>> NumericOptions(const std::string& help) {
  std::vector<std::pair<std::string, int>> options;
  std::istringstream lines(help);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string names, type;
    if (!(words >> names >> type) || names.rfind("-", 0) != 0) continue;
    if (type.rfind("FLOAT", 0) != 0 && type.rfind("INT", 0) != 0 && type.rfind("UINT", 0) != 0) {
      continue;
    }
    const std::string name = names.substr(names.rfind(',') + 1);
    const std::size_t times = line.find(" x ");
    options.emplace_back(name, times == std::string::npos ? 1 : std::stoi(line.substr(times + 3)));
  }
  return options;
}

// Every numeric option of every command refuses a value that is not finite or is absurdly
// large, with exit 2 and the option named, before anything is written. The commands come from
// `gearsim --help`, their options from each one's --help, so a new one is covered at once.
TEST(HostileCorpusTest, EveryNumericOptionRefusesNonFiniteAndHugeValues) {
  const testing::ScratchDir scratch;
  const std::string out = (scratch / "out").string();
  const std::string scene = testing::ScenePath("servo_pid.yaml");
  const std::string sweep = testing::ScenePath("lab_tables/pid.sweep.yaml");
  // A command line that is valid but for the option under test.
  const std::map<std::string, std::string> commands = {
      {"run", "run " + scene + " --out " + out},
      {"plot", ""},  // reads run folders; takes a time window as text
      {"analyze", "analyze " + scene},
      {"design pid", "design pid " + scene},
      {"design place", "design place"},
      {"design integral", "design integral"},
      {"design tune", "design tune " + scene + " --out " + out},
      {"batch", "batch " + sweep + " --out " + out},
      {"merge", ""},  // no numbers
      {"keys", ""},   // no numbers
      {"study backlash", "study backlash --out " + out},
  };
  auto subcommands = [](const std::string& help) {
    std::vector<std::string> names;
    const std::size_t start = help.find("Subcommands:");
    if (start == std::string::npos) return names;
    std::istringstream lines(help.substr(start));
    std::string line;
    std::getline(lines, line);
    while (std::getline(lines, line) && line.rfind("  ", 0) == 0) {
      std::istringstream words(line);
      std::string name;
      words >> name;
      names.push_back(name);
    }
    return names;
  };
  std::vector<std::string> pending = {""};
  Tally tally;
  int options = 0;
  while (!pending.empty()) {
    const std::string command = pending.back();
    pending.pop_back();
    const std::string help = RunCli(command + " --help").output;
    const std::vector<std::string> children = subcommands(help);
    for (const std::string& child : children) {
      pending.push_back(command.empty() ? child : command + " " + child);
    }
    if (!children.empty() || command.empty()) continue;
    ASSERT_TRUE(commands.count(command)) << "no valid command line for '" << command << "'";
    const std::string& base = commands.at(command);
    for (const auto& [name, count] : NumericOptions(help)) {
      ASSERT_FALSE(base.empty()) << command << " has numeric option " << name;
      ++options;
      for (const char* value : {"inf", "nan", "-inf", "1e300", "-1e300"}) {
        std::string values = value;
        for (int i = 1; i < count; ++i) values += ",1";
        ExpectRefused(base + " " + name + " " + values, name, out, tally);
      }
    }
  }
  EXPECT_GE(options, 30);  // the commands' numeric options, as counted when this was written
  tally.Print("numeric options");
}

}  // namespace
}  // namespace gearsim::sim
