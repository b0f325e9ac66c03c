#include "sim/analysis/analysis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "controllers/linear_analysis.h"
#include "models/servo/mesh_load_probe.h"
#include "sim/analysis/loop_response.h"
#include "sim/core/gear_mechanics.h"
#include "sim/core/units.h"
#include "sim/run/run_outputs.h"
#include "sim/run/run_scenario.h"
#include "sim/run/simulator.h"
#include "sim/scenario/scenario_loader.h"
#include "tests/support/files.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

// The cascade's specs without their bands: the attenuations judged only at an injected tone, as
// a run judges them.
const char* const kSpecsAtTones =
    "metrics.specs={overshoot_pct: 37, settling_time_s: 0.030, disturbance_attenuation: 1.0e-3, "
    "noise_attenuation: 1.0e-5}";

// The linear analysis of the cascade predicts the step response the nonlinear Bullet run then
// shows (5 um step, no saturation): overshoot and settling agree to a fraction of the run's
// sampling and of the plant's nonlinearity at that amplitude; and both judge the scene's specs.
TEST(AnalysisTest, CascadePredictionsMatchTheNonlinearRun) {
  const ScenarioConfig config = testing::LoadScene("maglev_cascade.yaml", {kSpecsAtTones});
  const Analysis a = AnalyzeScenario(config);
  ASSERT_TRUE(a.cascade && a.cascade->closed_loop_stable);
  const std::vector<SpecCheck>& checks = a.specs.checks;
  const RunResult run = RunScenario(config);
  ASSERT_TRUE(run.metrics.settling_time_s);
  ASSERT_EQ(checks.size(), 2u);  // no tone injected: the attenuation specs are not judged
  EXPECT_EQ(checks[0].name, "settling_time_s");
  EXPECT_EQ(checks[1].name, "overshoot_pct");
  EXPECT_NEAR(checks[1].value, run.metrics.overshoot_pct, 2.0);
  EXPECT_NEAR(checks[0].value, *run.metrics.settling_time_s, 2e-3);
  EXPECT_FALSE(checks[1].passed);  // 43 % against < 37 %
  EXPECT_EQ(a.specs.not_judged.size(), 2u);
  // C2's integrator: no steady-state error.
  EXPECT_NEAR(a.specs.values.steady_state_error, 0.0, 1e-15);
  std::printf("linear: overshoot %.2f %%, settling(2 %%) %.4f s; run: %.2f %%, %.4f s\n",
              checks[1].value, checks[0].value, run.metrics.overshoot_pct,
              *run.metrics.settling_time_s);
}

// One scene, one set of limits: `analyze` judges the scene's metrics.specs, as `run` does, so a
// changed limit changes both verdicts.
TEST(AnalysisTest, AnalyzeAndRunJudgeTheScenesOwnSpecs) {
  const ScenarioConfig config =
      testing::LoadScene("maglev_cascade.yaml", {kSpecsAtTones, "metrics.specs.overshoot_pct=50"});
  const std::vector<SpecCheck> checks = AnalyzeScenario(config).specs.checks;
  const RunResult run = RunScenario(config);
  ASSERT_EQ(checks.size(), run.metrics.checks.size());
  for (std::size_t i = 0; i < checks.size(); ++i) {
    EXPECT_EQ(checks[i].name, run.metrics.checks[i].name);
    EXPECT_EQ(checks[i].limit, run.metrics.checks[i].limit);
    EXPECT_EQ(checks[i].passed, run.metrics.checks[i].passed) << checks[i].name;
  }
  EXPECT_EQ(checks[1].limit, 50.0);
  EXPECT_TRUE(checks[1].passed);  // 44.8 % predicted, 43.0 % run: both under 50
}

// The attenuation specs judged on the linear model at the scene's own tone agree with what the
// run measures at the true output, once the run's late window is clear of the step's transient
// (0.5 s run, 0.2 s window; the residuals seen: 0.2 % for the 50 Hz input sine, 1.8 % for the
// 1.5 kHz sensor sine, whose output is a few nm).
TEST(AnalysisTest, ToneAttenuationOnTheLinearModelMatchesTheRun) {
  struct Case {
    std::string set, metric;
    double tolerance;
  };
  const std::vector<Case> cases = {
      {"disturbance={type: sine, volts: 0.6, frequency_Hz: 50, start_s: 0}",
       "disturbance_attenuation", 0.01},
      {"plant.sensor={noise: sine, level_mm: 0.01, frequency_Hz: 1500}", "noise_attenuation", 0.05},
  };
  for (const Case& c : cases) {
    const ScenarioConfig config = testing::LoadScene(
        "maglev_cascade.yaml",
        {kSpecsAtTones, c.set, "simulation.duration_s=0.5", "metrics.late_window_s=0.2"});
    const std::vector<SpecCheck> checks = AnalyzeScenario(config).specs.checks;
    const RunResult run = RunScenario(config);
    ASSERT_EQ(checks.size(), 3u) << c.metric;
    EXPECT_EQ(checks[2].name, c.metric);
    EXPECT_NEAR(checks[2].value / run.metrics.checks[2].value, 1.0, c.tolerance) << c.metric;
    EXPECT_EQ(checks[2].passed, run.metrics.checks[2].passed) << c.metric;
  }
}

TEST(AnalysisTest, MaglevStructuralAnswers) {
  const Analysis a = AnalyzeScenario(testing::LoadScene("maglev_cascade.yaml"));
  EXPECT_EQ(a.reachability_rank, 3);
  ASSERT_EQ(a.observability_ranks.size(), 2u);
  EXPECT_EQ(a.observability_ranks[0].sensor, "h");
  EXPECT_EQ(a.observability_ranks[0].rank, 3);
  EXPECT_EQ(a.observability_ranks[1].sensor, "i");
  EXPECT_EQ(a.observability_ranks[1].rank, 1);
  ASSERT_TRUE(a.velocity_feedback);
  EXPECT_FALSE(a.velocity_feedback->can_stabilize);
  EXPECT_NEAR(a.open_loop_poles[0].real(), 7.6307606, 1e-6);
  // The inner loop encircles -1 once, as its one unstable open-loop pole requires.
  ASSERT_TRUE(a.inner_loop);
  EXPECT_EQ(a.inner_loop->nyquist_encirclements, 1);
  EXPECT_EQ(a.inner_loop->open_loop_rhp_poles, 1);
  EXPECT_NEAR(a.inner_loop->stable_gain_bands.at(0).low, 0.7906, 1e-4);
}

// The servo with the lab PID: the plant transfer function of docs/model.md and a stable loop.
TEST(AnalysisTest, ServoPlantAndLoop) {
  const Analysis a = AnalyzeScenario(testing::LoadScene("servo_pid.yaml"));
  EXPECT_NEAR(a.plant.model.num.at(0), 0.10738, 1e-12);
  EXPECT_NEAR(a.plant.model.den.at(1), 0.0115304644, 1e-12);
  ASSERT_EQ(a.observability_ranks.size(), 1u);
  EXPECT_EQ(a.observability_ranks[0].rank, 2);
  ASSERT_TRUE(a.loop);
  EXPECT_TRUE(a.loop->closed_loop_stable);
  EXPECT_EQ(a.loop->nyquist_encirclements, 0);
  ASSERT_EQ(a.loop->margins.gain_crossovers.size(), 1u);
  EXPECT_GT(a.loop->margins.gain_crossovers[0].margin, 0.0);
  // The JSON edge carries the same numbers under unit-named keys.
  const nlohmann::json j = ToJson(a);
  EXPECT_EQ(double(j["plant"]["tf_rad_per_V"]["num"][0]), a.plant.model.num[0]);
  EXPECT_EQ(double(j["loop"]["gain_crossovers"][0]["phase_margin_deg"]),
            RadToDeg(a.loop->margins.gain_crossovers[0].margin));
  EXPECT_EQ(j["observability_rank"]["potentiometer"], 2);
}

double Nearest(const std::vector<std::complex<double>>& set, std::complex<double> p) {
  double best = INFINITY;
  for (const auto& q : set) best = std::min(best, std::abs(q - p));
  return best;
}

// The textbook P loop on the type-1 servo: 1 + kp P = 0 is J_eq R s^2 + (R b_eq + N^2 k^2) s +
// N k kp = 0, two poles in the left half plane and nothing at s = 0 (a P controller has no
// integrator to leave a hidden mode there). Also without a derivative filter and with forward
// Euler, whose filter pole 1 - T / tau_L would divide by 0: the controller as it runs and its
// sampled model stay finite, and the sampled loop is stable.
TEST(AnalysisTest, AProportionalLoopIsStableAsTheTextbookSays) {
  const ScenarioConfig config = testing::LoadScene(
      "servo_pid.yaml", {"controller.ki=0", "controller.kd=0", "controller.derivative_filter_s=0"});
  const Analysis a = AnalyzeScenario(config);
  ASSERT_TRUE(a.loop);
  const double kp = config.controller.pid.kp;
  const auto& den = a.plant.model.den;  // P = num / (den0 s^2 + den1 s)
  const double n = a.plant.model.num.back();
  const std::complex<double> disc =
      std::sqrt(std::complex<double>(den[1] * den[1] - 4.0 * den[0] * kp * n));
  ASSERT_EQ(a.loop->closed_loop_poles.size(), 2u);
  for (const std::complex<double> root :
       {(-den[1] + disc) / (2.0 * den[0]), (-den[1] - disc) / (2.0 * den[0])}) {
    EXPECT_LT(Nearest(a.loop->closed_loop_poles, root), 1e-9 * std::abs(root)) << root;
  }
  EXPECT_TRUE(a.loop->closed_loop_stable);
  EXPECT_TRUE(a.sampled.stable);
  EXPECT_GT(a.sampled.largest_z_pole_magnitude, 0.9);  // the loop's own slow poles, not garbage
  EXPECT_LT(a.sampled.largest_z_pole_magnitude, 1.0);
  const RunResult run = RunScenario(config);
  EXPECT_TRUE(std::isfinite(run.metrics.iae));
}

// The sampled closed loop (F, G, H) is the scene's controller object as it runs around the
// plant's exact ZOH model: a reference step and an input offset, sample by sample.
// Every single-block controller gets the classic loop analysis, on either plant: a PD on the
// maglev closes 1 + C P = 0, whose roots are the eigenvalues of the state-space loop with unity
// feedback, A_L - B_L C_L (D_L = 0, the plant being strictly proper).
TEST(AnalysisTest, APidOnTheMaglevHasItsClassicLoop) {
  std::string text = testing::ReadFile(testing::ScenePath("maglev_cascade.yaml"));
  const std::size_t from = text.find("controller:\n"), to = text.find("metrics:\n");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  text.replace(from, to - from,
               "controller: {type: pid, kp: 3000, kd: 50, derivative_filter_s: 0.0005}\n");
  const ScenarioConfig config = LoadScenarioText(text, "maglev_pd.yaml");
  const Analysis a = AnalyzeScenario(config);
  ASSERT_TRUE(a.loop);
  const controllers::StateSpace l = LoopOf(config).open_loop;
  ASSERT_EQ(l.d.norm(), 0.0);
  const Eigen::VectorXcd eig = (l.a - l.b * l.c).eigenvalues();
  ASSERT_EQ(a.loop->closed_loop_poles.size(), static_cast<std::size_t>(eig.size()));
  for (const std::complex<double> p : eig) {
    EXPECT_LT(Nearest(a.loop->closed_loop_poles, p), 1e-6 * std::abs(p)) << p;
  }
  EXPECT_EQ(a.loop->closed_loop_stable, a.sampled.stable);
}

TEST(AnalysisTest, SampledLoopIsTheControllerAsItRuns) {
  for (const char* scene : {"servo_pid.yaml", "maglev_cascade.yaml", "maglev_lead.yaml"}) {
    ScenarioConfig config = testing::LoadScene(scene);
    config.controller.pid.command_min = config.controller.limits.min = -1e9;
    config.controller.pid.command_max = config.controller.limits.max = 1e9;
    const ScenarioLoop loop = LoopOf(config);
    const controllers::StateSpace held = controllers::Discretize(
        loop.plant, loop.period_s, {controllers::Discretization::kZoh, 0.0});
    std::unique_ptr<controllers::Controller> controller = MakeController(config);
    const controllers::SampledLoop& s = loop.sampled_closed_loop;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(held.order()), z = Eigen::VectorXd::Zero(s.f.rows());
    const double d = 0.01;
    double worst = 0.0, largest = 0.0;
    for (int k = 0; k < 2000; ++k) {
      // The step after the first sample (the PID takes its first error as the previous one).
      const double r = k < 10 ? 0.0 : 1e-3;
      const double y = (held.c * x)(0, 0);
      double u = 0.0;
      controller->Update(k * loop.period_s, loop.period_s, {&r, 1}, {&y, 1}, {&u, 1});
      x = held.a * x + held.b * (u + d);
      z = s.f * z + s.g * Eigen::Vector2d(r, d);
      worst = std::max(worst, std::abs((held.c * x)(0, 0) - (s.h * z)(0, 0)));
      largest = std::max(largest, std::abs((held.c * x)(0, 0)));
    }
    EXPECT_LT(worst, 1e-9 * largest) << scene;
  }
}

// The step the sampled linear loop predicts is the Bullet run's, for steps small enough to stay
// linear (no saturation; for the maglev a 0.05 um step keeps the coil current within 1 % of
// i_eq, while the scene's 5 um step swings it by tens of percent and lowers the overshoot by
// 1.7 points). What remains is Bullet's first-order integration error: 0.1 to 0.2 points of
// overshoot, a sample or two of settling.
TEST(AnalysisTest, PredictedStepIsTheSmallStepRun) {
  struct Case {
    const char* scene;
    std::vector<std::string> sets;
    double overshoot_points, settling_s;
  };
  const std::vector<Case> cases = {
      {"servo_pid.yaml", {"reference.amplitude_deg=1"}, 0.3, 2e-3},
      {"servo_feedforward.yaml", {"reference.amplitude_deg=1"}, 0.3, 2e-3},
      {"servo_integral.yaml", {"reference.amplitude_deg=1"}, 0.3, 2e-3},
      {"maglev_cascade.yaml", {"reference.amplitude_mm=0.00005"}, 0.5, 5e-4},
  };
  for (const Case& c : cases) {
    std::vector<std::string> sets = c.sets;
    sets.push_back("disturbance.type=none");
    sets.push_back("metrics.settling_band_pct=2");
    const ScenarioConfig config = testing::LoadScene(c.scene, sets);
    const PredictedStep predicted = AnalyzeScenario(config).sampled.predicted_step;
    const RunResult run = RunScenario(config);
    ASSERT_TRUE(run.metrics.settling_time_s) << c.scene;
    ASSERT_TRUE(predicted.step.settling_time_s && predicted.step.rise_time_s) << c.scene;
    EXPECT_NEAR(predicted.step.overshoot_pct, run.metrics.overshoot_pct, c.overshoot_points)
        << c.scene;
    EXPECT_NEAR(*predicted.step.settling_time_s, *run.metrics.settling_time_s, c.settling_s)
        << c.scene;
    EXPECT_NEAR(*predicted.step.rise_time_s, *run.metrics.rise_time_s,
                1.01 * config.time.control_period_s)
        << c.scene;
    EXPECT_NEAR(predicted.final_value, 1.0, 1e-9) << c.scene;
  }
}

// The sampled loop's z-poles two ways: eigenvalues of the closed-loop matrix (the report) and
// the roots of den + num of L(z) = C(z) P_zoh(z) (ss -> tf of the sampled open loop).
TEST(AnalysisTest, SampledClosedLoopPolesTwoWays) {
  for (const char* scene : {"servo_pid.yaml", "maglev_cascade.yaml"}) {
    const ScenarioConfig config = testing::LoadScene(scene);
    const Analysis a = AnalyzeScenario(config);
    const ScenarioLoop loop = LoopOf(config);
    const controllers::TransferFunction l =
        controllers::ToTransferFunction(*loop.sampled_open_loop);
    const auto roots = controllers::Roots(controllers::Add(l.den, l.num));
    const Poles& reported = a.sampled.z_poles;
    ASSERT_EQ(roots.size(), reported.size()) << scene;
    // The maglev's seven z-poles crowd within 0.4 of z = 1, where polynomial roots lose about
    // ten digits: 1e-5 there, 1e-9 for the servo.
    const double tolerance = KindOf(config.plant) == PlantKind::kServo ? 1e-9 : 1e-5;
    for (const auto& r : roots) EXPECT_LT(Nearest(reported, r), tolerance) << scene << " " << r;
    EXPECT_TRUE(a.sampled.stable);
  }
}

// Separation principle in the sampled loop: with the nominal plant its poles are the
// controller's (sampled) and the observer's, which sit exactly where they were placed.
TEST(AnalysisTest, StateFeedbackObserverPolesAppearInTheSampledLoop) {
  const Analysis a = AnalyzeScenario(testing::LoadScene("servo_integral.yaml"));
  ASSERT_TRUE(a.state_feedback && a.state_feedback->design);
  const StateFeedbackAnalysis& sf = *a.state_feedback;
  ASSERT_FALSE(sf.observer_poles.empty());
  for (const auto& p : sf.observer_poles) {
    EXPECT_LT(Nearest(a.sampled.s_equivalents, p), 1e-6 * std::abs(p)) << p;
  }
  // The ideal-state continuous loop has the designed poles -2 sigma +- j w_d, -3 sigma.
  for (const auto& p : sf.design->poles) {
    EXPECT_LT(Nearest(sf.continuous_closed_loop_poles, p), 1e-9 * std::abs(p)) << p;
  }
  EXPECT_NEAR(sf.steady_state.alpha, 1.0, 1e-12);
  EXPECT_NEAR(sf.steady_state.beta, 0.0, 1e-12);
}

// --bode: the plant columns are the P(s) of docs/model.md = N k / (s (R J_eq s + N^2 k^2)) written
// out again here, the phase is continuous, and at the row where |L| crosses 0 dB the phase is the
// margin the analysis reports.
TEST(AnalysisTest, BodeTableIsThePlantAndTheLoop) {
  const ScenarioConfig config = testing::LoadScene("servo_pid.yaml");
  const testing::ScratchDir scratch;
  const std::string path = (scratch / "bode.csv").string();
  WriteBode(path, LoopOf(config), 0.1);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("frequency_rad_s,frequency_Hz,plant_dB,plant_deg,loop_dB", 0), 0u);
  const double n = 14.0, k = 7.67e-3, r = 2.6, j = 3.87e-7 * n * n + 3.42e-5;
  std::vector<std::array<double, 8>> rows;
  while (std::getline(in, line)) {
    std::array<double, 8> row{};
    std::stringstream fields(line);
    for (double& v : row) {
      std::string field;
      std::getline(fields, field, ',');
      v = std::stod(field);
    }
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 400u);
  double crossover_phase = NAN;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::complex<double> s(0.0, rows[i][0]);
    const std::complex<double> p = n * k / (s * (r * j * s + n * n * k * k));
    EXPECT_NEAR(rows[i][2], 20.0 * std::log10(std::abs(p)), 1e-9);
    // Continuous phase, except that the sampled loop's ZOH sampling zero near z = -1 turns its
    // phase by ~180 deg within the last octave below pi / T, faster than the grid.
    if (i > 0 && rows[i][0] < 0.5 * 3141.59) {
      for (int c : {3, 5, 7}) EXPECT_LT(std::abs(rows[i][c] - rows[i - 1][c]), 10.0) << i;
    }
    if (i > 0) {
      if (rows[i - 1][4] > 0.0 && rows[i][4] <= 0.0) crossover_phase = rows[i][5];
    }
  }
  const Analysis a = AnalyzeScenario(config);
  ASSERT_TRUE(a.loop && !a.loop->margins.gain_crossovers.empty());
  const double margin = RadToDeg(a.loop->margins.gain_crossovers[0].margin);
  EXPECT_NEAR(crossover_phase, margin - 180.0, 1.0);  // one row of the log grid is ~0.3 deg
}

// A PID without a derivative filter is improper, C = kp + ki/s + kd s, yet its loop L = C P is
// proper: the continuous open loop is kp + ki/s + kd s times the servo's textbook P(s) at every
// frequency, the margins come out of it, and the sampled loop is the backward difference the
// controller runs.
TEST(AnalysisTest, IdealDerivativePidHasAnHonestLoop) {
  ScenarioConfig config = testing::LoadScene("servo_pid.yaml");
  config.controller.pid.derivative_filter_s = 0.0;
  const controllers::PidParams& pid = config.controller.pid;
  ASSERT_NE(pid.kd, 0.0);
  const ScenarioLoop loop = LoopOf(config);
  const double n = 14.0, k = 7.67e-3, r = 2.6, j = 3.87e-7 * n * n + 3.42e-5;
  for (double w : {0.3, 3.0, 30.0, 300.0, 3000.0}) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> p = n * k / (s * (r * j * s + n * n * k * k));
    const std::complex<double> c = pid.kp + pid.ki / s + pid.kd * s;
    const std::complex<double> l = ContinuousAt(loop.open_loop, w);
    EXPECT_LT(std::abs(l - c * p), 1e-9 * std::abs(c * p)) << w;
  }
  const Analysis a = AnalyzeScenario(config);
  ASSERT_TRUE(a.loop);
  EXPECT_TRUE(a.loop->closed_loop_stable);
  ASSERT_FALSE(a.loop->margins.gain_crossovers.empty());
  EXPECT_GT(a.loop->margins.gain_crossovers[0].margin, 0.0);
  EXPECT_TRUE(a.sampled.stable);
}

// analyze of a teeth scene: per tooth mesh its contact ratio and play, and with runout the play's
// range along the revolution, the same numbers a run's probe is held to (gear_errors.h).
TEST(AnalysisTest, ATeethSceneReportsItsMeshAndThePlayAlongTheRevolution) {
  const ScenarioConfig config =
      testing::LoadScene("servo_pid_teeth.yaml", {"plant.gears.load.runout_mm=0.02"});
  const Analysis a = AnalyzeScenario(config);
  ASSERT_EQ(a.tooth_meshes.size(), 1u);
  const ToothMeshAnalysis& t = a.tooth_meshes[0];
  const models::GearTrainParams& train = config.servo().train;
  const MeshGeometry g = models::MeshGeometryOf(train, models::Mesh::kMotorLoad);
  EXPECT_EQ(t.mesh, "motor_load");
  EXPECT_EQ(t.contact_ratio, g.contact_ratio);
  EXPECT_EQ(t.play_rad, g.play_at_driven_rad);
  double low = 1.0, high = 0.0;
  for (const PlayAtAngle& p : models::PlayAlongRevolutionOf(train, models::Mesh::kMotorLoad)) {
    low = std::min(low, p.play_rad);
    high = std::max(high, p.play_rad);
  }
  EXPECT_EQ(t.play_min_rad, low);
  EXPECT_EQ(t.play_max_rad, high);
  EXPECT_LT(t.play_min_rad, t.play_rad);  // e = 10 um swings it both ways
  EXPECT_GT(t.play_max_rad, t.play_rad);
  const nlohmann::json j = ToJson(a);
  EXPECT_EQ(j["meshes"]["motor_load"]["play_min_deg"].get<double>(), RadToDeg(low));
  EXPECT_NE(AnalysisReport(a).find("tooth mesh motor_load: contact ratio 1.7135"),
            std::string::npos);
}

// Compliant teeth with friction: analyze reports the model's ISO stiffness, the probe's, the
// static TE and the efficiency; the probe's torque is the motor's stall torque at the load gear.
TEST(AnalysisTest, ACompliantMeshReportsItsStiffnessTransmissionErrorAndEfficiency) {
  const ScenarioConfig config =
      testing::LoadScene("servo_pid_teeth.yaml", {"plant.meshes.motor_load.tooth_stiffness=iso6336",
                                                  "plant.meshes.motor_load.tooth_friction=0.1"});
  const Analysis a = AnalyzeScenario(config);
  ASSERT_EQ(a.tooth_meshes.size(), 1u);
  ASSERT_TRUE(a.tooth_meshes[0].loaded.has_value());
  const LoadedToothMesh& l = *a.tooth_meshes[0].loaded;
  // k_phi 5 V / R through the gearhead (N = 14), the load and motor gears alike: 0.2065 N m.
  EXPECT_NEAR(l.torque_Nm, 7.67e-3 * 5.0 / 2.6 * 14.0, 1e-12);
  const models::GearTrainParams& train = config.servo().train;
  const MeshGeometry g = models::MeshGeometryOf(train, models::Mesh::kMotorLoad);
  const Iso6336Stiffness iso =
      Iso6336MethodB(train.motor_gear, train.load_gear, g.contact_ratio, 206e9, 206e9);
  ASSERT_TRUE(l.compliance.has_value());
  EXPECT_DOUBLE_EQ(l.compliance->single_N_per_mm_um, iso.single_N_per_mm_um);
  EXPECT_NEAR(l.compliance->mesh_N_per_mm_um, iso.mesh_N_per_mm_um, 1e-12);
  // Between the harmonic mean of the ideal zones and ISO's arithmetic mean (the models test
  // derives the bracket).
  const double eps = g.contact_ratio;
  EXPECT_GT(l.measured_mesh_stiffness_N_per_mm_um,
            iso.single_N_per_mm_um / ((2.0 - eps) + (eps - 1.0) / 1.75));
  EXPECT_LT(l.measured_mesh_stiffness_N_per_mm_um, iso.mesh_N_per_mm_um);
  EXPECT_DOUBLE_EQ(
      l.mesh_efficiency_formula,
      1.0 - 0.1 * OhlendorfLossFactor(g, train.motor_gear.teeth, train.load_gear.teeth));
  // Within the spread of the sharing assumptions (3.2 % of mu H_v) and the probe's energy
  // balance at the stall torque (2e-4; docs/model.md, "Tooth friction").
  const double loss = 1.0 - l.mesh_efficiency_formula;
  EXPECT_NEAR(l.mesh_efficiency, l.mesh_efficiency_formula, 0.032 * loss + 2e-4);
  // The default step does not resolve the mode: backward Euler's damping at w_n dt = 1.77.
  ASSERT_TRUE(l.compliance.has_value());
  EXPECT_FALSE(l.compliance->Resolves(config.time.physics_step_s));
  const double x = l.compliance->WnDt(config.time.physics_step_s);
  EXPECT_NEAR(l.compliance->NumericalDampingRatio(config.time.physics_step_s),
              std::log(1.0 + x * x) / (2.0 * std::atan(x)), 1e-15);
  const nlohmann::json j = ToJson(a)["meshes"]["motor_load"];
  for (const char* key : {"mesh_stiffness_N_per_mm_um", "measured_mesh_stiffness_N_per_mm_um",
                          "loaded_te_pp_um", "mesh_efficiency", "mesh_efficiency_formula"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["loaded_te"].size(), static_cast<std::size_t>(models::kLoadSamples));
  const std::string text = AnalysisReport(a);
  EXPECT_NE(text.find("c_gamma_alpha 20.8 N/(mm um) (ISO 6336-1)"), std::string::npos) << text;
  EXPECT_NE(text.find("= 1 - mu H_v"), std::string::npos);
}

// Polyamide wheels (E = 3 GPa; the mesh's mode at 340 Hz) at a step that resolves their mode:
// the numeric linearization's warm-up impact, critically damped, leaves the contact closed, and the
// loaded-mesh probe rolls for at least 200 of the mode's periods, so that it reads the same
// stiffness as at the default step, where 4000 steps are already 136 periods (docs/model.md,
// "Tooth compliance"). Measured: 0.3414 and 0.3398 N/(mm um), efficiency 1.0042 and 1.0023.
TEST(AnalysisTest, ACompliantMeshAnalysesAtAStepThatResolvesItsMode) {
  const std::vector<std::string> polyamide = {"plant.gears.motor.youngs_modulus_GPa=3",
                                              "plant.gears.load.youngs_modulus_GPa=3",
                                              "plant.meshes.motor_load.tooth_stiffness=iso6336"};
  std::vector<std::string> fine = polyamide;
  fine.push_back("simulation.physics_step_s=8e-6");
  const ScenarioConfig coarse_config = testing::LoadScene("servo_pid_teeth.yaml", polyamide);
  const ScenarioConfig fine_config = testing::LoadScene("servo_pid_teeth.yaml", fine);
  const Analysis coarse = AnalyzeScenario(coarse_config);
  const Analysis resolved = AnalyzeScenario(fine_config);
  ASSERT_EQ(resolved.tooth_meshes.size(), 1u);
  ASSERT_TRUE(resolved.tooth_meshes[0].loaded.has_value());
  const LoadedToothMesh& a = *coarse.tooth_meshes[0].loaded;
  const LoadedToothMesh& b = *resolved.tooth_meshes[0].loaded;
  ASSERT_TRUE(b.compliance.has_value());
  EXPECT_TRUE(b.compliance->Resolves(8e-6));
  const models::LoadRollSteps steps = models::LoadRollStepsOf(
      fine_config.servo().train, models::Mesh::kMotorLoad, fine_config.time.physics_step_s);
  EXPECT_GE(steps.roll * 8e-6 * b.compliance->natural_frequency_Hz, models::kLoadRollModePeriods);
  EXPECT_EQ(steps.roll % models::kLoadSamples, 0);
  std::printf("measured %.4f / %.4f N/(mm um), efficiency %.5f / %.5f\n",
              a.measured_mesh_stiffness_N_per_mm_um, b.measured_mesh_stiffness_N_per_mm_um,
              a.mesh_efficiency, b.mesh_efficiency);
  EXPECT_NEAR(b.measured_mesh_stiffness_N_per_mm_um / a.measured_mesh_stiffness_N_per_mm_um, 1.0,
              0.05);
  EXPECT_NEAR(b.mesh_efficiency, 1.0, 0.005);  // no friction; the read accuracy for soft wheels
}

// The hunting spec on the exact map (docs/model.md section 5): the lab PID's judged value is the
// largest attracting cycle of the scan (kicks and the scene's step), and the Bullet run kicked
// as the study kicks it hunts with that peak to peak (both at the control instants; within 1 %).
TEST(AnalysisTest, TheHuntingSpecIsJudgedOnTheExactMap) {
  const ScenarioConfig config =
      testing::LoadScene("servo_pid_backlash.yaml", {"metrics.specs.hunting_pp_deg=0.85"});
  const Analysis a = AnalyzeScenario(config);
  const SpecCheck* check = nullptr;
  for (const SpecCheck& c : a.specs.checks) {
    if (c.name == "hunting_pp_deg") check = &c;
  }
  ASSERT_NE(check, nullptr);
  ASSERT_TRUE(a.hunting.has_value());
  const HuntingCycle* largest = a.hunting->largest_attracting();
  ASSERT_NE(largest, nullptr);
  // The largest of the cycle and the starts' late swings: one window after settling the swing is
  // the cycle's to within its convergence.
  EXPECT_GE(check->value, RadToDeg(largest->pp_rad));
  EXPECT_NEAR(check->value / RadToDeg(largest->pp_rad), 1.0, 1e-4);
  EXPECT_TRUE(check->passed);  // 0.809 deg
  EXPECT_EQ(a.hunting->kicks.back().step_rad, config.reference.step_size());
  const RunResult kicked = RunScenario(testing::LoadScene(
      "servo_pid_backlash.yaml",
      {"metrics.specs.hunting_pp_deg=0.85", "plant.load_kick={time_s: 3, speed_deg_s: 20}"}));
  ASSERT_TRUE(kicked.metrics.hunting.has_value());
  EXPECT_NEAR(kicked.metrics.hunting->peak_to_peak / check->value, 1.0, 0.01);
  // Without play the map has nothing to judge, and says so.
  const Analysis rigid =
      AnalyzeScenario(testing::LoadScene("servo_pid.yaml", {"metrics.specs.hunting_pp_deg=0.85"}));
  ASSERT_EQ(rigid.specs.not_judged.size(), 1u);
  EXPECT_EQ(rigid.specs.not_judged[0], "hunting_pp_deg: no play in the motor-load mesh");
}

// A loop can rattle irregularly for longer than a run lasts, with no cycle for the map to find: a
// high-gain PID (kp 202 V/rad), which a tuner holding the hunting spec to attracting cycles only
// took for one that rests. Every start of the scan is still moving when watched, so the judged
// value is their late swing, and the Bullet run's late window shows the same rattle (1.47 deg,
// 1.54 by the map).
TEST(AnalysisTest, ALateRattleCountsAsHunting) {
  const ScenarioConfig config = testing::LoadScene(
      "servo_pid_backlash.yaml",
      {"metrics.specs.hunting_pp_deg=0.85",
       "controller={type: pid, kp: 201.86967593411538, ki: 3835.612175762673, kd: "
       "1.6077344726774674, derivative_filter_s: 0.0008235918432560642, derivative_discretization: "
       "forward_euler, integrator_discretization: forward_euler, anti_windup: back_calculation, "
       "back_calculation_gain: 0.005854657027150196}"});
  const Analysis a = AnalyzeScenario(config);
  ASSERT_TRUE(a.hunting.has_value());
  EXPECT_EQ(a.hunting->largest_attracting(), nullptr);
  double judged = 0.0;
  for (const SpecCheck& c : a.specs.checks) {
    if (c.name == "hunting_pp_deg") judged = c.value;
  }
  EXPECT_GT(judged, 1.0);
  const RunResult run = RunScenario(config);
  ASSERT_TRUE(run.metrics.hunting.has_value());
  EXPECT_GT(run.metrics.hunting->peak_to_peak, 1.0);
  EXPECT_NEAR(run.metrics.hunting->peak_to_peak / judged, 1.0, 0.15);
}

}  // namespace
}  // namespace gearsim::sim
