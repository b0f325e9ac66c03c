#include "sim/scenario/scenario_record.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "sim/run/run_outputs.h"
#include "sim/run/run_scenario.h"
#include "sim/scenario/scenario_loader.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

// The record of a scene, loaded back (from its text, and from metrics.json's JSON of it), records
// the same text and runs the same time series, bit for bit: nothing of the configuration is lost
// or rounded on the way (the shipped scenes, and variants that reach every form the record
// writes: elastic meshes, explicit wheel inertias, steps and sine references, noise, prewarp,
// filtered-derivative state feedback, a load kick, an explicit camera, the maglev's initial
// state and offsets).
TEST(ScenarioRecordTest, ARecordLoadsBackToTheSameRecord) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"servo_pid.yaml", {}},
      {"servo_pid_backlash.yaml", {}},
      {"servo_feedforward.yaml", {}},
      {"servo_feedforward_a110.yaml", {}},
      {"servo_integral.yaml", {}},
      {"servo_integral_a120.yaml", {}},
      {"maglev_lead.yaml", {}},
      {"maglev_cascade.yaml", {}},
      {"servo_pid.yaml",
       {"plant.meshes.load_sensor={backlash_deg: 0.3, law: elastic, stiffness_Nm_per_rad: 40, "
        "damping_Nm_s_per_rad: 0.002, damper: linear}",
        "plant.inertia_mode=per_wheel", "plant.gears.load.inertia_kg_m2=3e-5",
        "plant.load_kick={time_s: 1.2, speed_deg_s: 30}", "plant.sensor.adc_bits=10",
        "plant.sensor.noise_std_V=0.001", "controller.derivative_filter_s=0",
        "controller.derivative_discretization=backward_euler",
        "reference={type: steps, steps: [{time_s: 0.5, value_deg: 10}, {time_s: 1, value_deg: "
        "-5}]}",
        "metrics={settling_band_deg: 0.5, hunting_window_s: 0.3, specs: {settling_time_s: 1, "
        "steady_state_error_deg: 0.1, hunting_pp_deg: 0.9}}",
        "render={eye_m: [0.1, 0.2, 0.3], target_m: [0, 0, 0], field_of_view_deg: 40}"}},
      {"servo_feedforward.yaml",
       {"controller.estimator={type: filtered_derivative, derivative_filter_s: 0.003}",
        "reference={type: sine, amplitude_deg: 5, offset_deg: 1, frequency_Hz: 2, time_s: 0.5}",
        "disturbance={type: sine, volts: 0.1, frequency_Hz: 3, start_s: 0.2}"}},
      {"maglev_cascade.yaml",
       {"controller.prewarp_Hz=50", "controller.discretization=zoh", "plant.alpha_H=0.05",
        "plant.beta_ohm=-2", "plant.initial={gap_mm: 315, speed_m_s: 0.01, current_A: 0.7}",
        "plant.sensor={noise: sine, level_mm: 0.001, frequency_Hz: 300}"}},
  };
  for (auto [scene, sets] : cases) {
    // Servo runs cut to 1.6 s (the steps end at 1 s, the metrics' window is 0.5 s).
    if (scene.rfind("servo", 0) == 0) sets.push_back("simulation.duration_s=1.6");
    const ScenarioConfig config = testing::LoadScene(scene, sets);
    const std::string record = RecordScenario(config);
    const ScenarioConfig loaded = LoadScenarioText(record, "recorded.yaml");
    EXPECT_EQ(RecordScenario(loaded), record) << scene << " with " << sets.size() << " overrides";
    // The same from metrics.json's JSON of it, where every number became a double (the plot
    // reader's way back).
    const ScenarioConfig from_json =
        LoadRecordedScenario(ScenarioTreeOf(ScenarioJson(config)), "metrics.json");
    EXPECT_EQ(RecordScenario(from_json), record) << scene << " from its JSON";
    // And it runs as the original did, bit for bit: the time series are the same bytes.
    std::ostringstream original, again;
    RunScenario(config).recorder.WriteCsv(original);
    RunScenario(loaded).recorder.WriteCsv(again);
    EXPECT_TRUE(original.str() == again.str()) << scene << " with " << sets.size() << " overrides";
  }
}

}  // namespace
}  // namespace gearsim::sim
