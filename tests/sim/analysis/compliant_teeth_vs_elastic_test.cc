// The compliant teeth (ISO 6336-1 pairs as Bullet's soft contacts) against the lumped elastic law:
// the lab PID's step and its kicked hunting cycle, on polyamide wheels (E = 3 GPa on both, the
// mesh's mode at 340 Hz) at dt = 1e-5 s (w_n dt = 0.021).
//
// The lumped law that should give the same answer, derived before looking:
// - each pair's contact is the implicit spring-damper F = k delta_(n+1) + c v_(n+1), c = tau k
//   (docs/model.md, "Tooth compliance"); with delta_(n+1) = delta_n + v_(n+1) dt that is exactly
//   F = k delta_n + (tau + dt) k v_(n+1): a Kelvin-Voigt contact whose damper is (tau + dt) k,
//   pushing from the first instant of contact. So the elastic law with `damper: linear` and
//   d = (tau + dt) k;
// - k is the pairs' summed stiffness where the load rests: both the 10 deg step's and the 50 deg
//   set point's last impacts are in the two-pair zone (the test checks the recorded pairs), where
//   ISO's distribution sums to c' b (PairStiffnessShare(s) + PairStiffnessShare(s + 1)) =
//   1.75 c' b along the line of action, k = 1.75 c' b r_b2^2 at the load gear; not the mesh's
//   mean c_gamma_alpha b r_b2^2.
// What should still differ, and so the tolerances:
// - the stiffness's variation: where a cycle's impacts leave the two-pair zone the sum drops
//   towards c' b; the hunting cycle never does (checked), the step's transit does for a few
//   samples before the load reaches its set point;
// - the schemes: the teeth's contacts are implicit and start at Bullet's speculative onset, the
//   lumped torque is explicit from the step's start; both are first order in dt, here within a
//   few tenths of a percent of their dt -> 0 limits (docs/model.md, "Tooth compliance").
// Hence the hunting cycle's peak to peak within 0.5 %; the step's IAE and ISE, integrals over the
// whole step, within 0.1 %; its overshoot, the peak of a rattle between the flanks, within 0.25
// percentage points: the elastic law's own overshoot moves by up to 0.2 points when k moves by
// 1 % (measured at k = 1.75 c' b r_b2^2 +-1 %, +-2 %), so a tighter bound would test the chaos.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "models/servo/tooth_compliance.h"
#include "sim/core/gear_mechanics.h"
#include "sim/core/units.h"
#include "sim/run/run_outputs.h"
#include "sim/run/run_scenario.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

using testing::LoadScene;

const std::vector<std::string> kPolyamideTeeth = {
    "plant.gears.motor.youngs_modulus_GPa=3", "plant.gears.load.youngs_modulus_GPa=3",
    "plant.meshes.motor_load.tooth_stiffness=iso6336", "simulation.physics_step_s=1e-5"};

const std::vector<std::string> kStep = {"reference.amplitude_deg=10", "metrics.settling_band_pct=5",
                                        "simulation.duration_s=2"};
const std::vector<std::string> kKickedHunting = {
    "plant.load_kick.time_s=1.5", "plant.load_kick.speed_deg_s=20", "simulation.duration_s=3"};

std::vector<std::string> Joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The teeth's mesh, and the stiffnesses of the lumped law that stands for it.
struct Mesh {
  double play_rad = 0.0;
  double tau_s = 0.0;      // each pair's damping over its stiffness
  double two_pairs = 0.0;  // N m/rad at the load gear: the two-pair zone's summed stiffness
  double mean = 0.0;       // c_gamma_alpha b r_b2^2
};

Mesh MeshOf(const ScenarioConfig& teeth) {
  const models::GearTrainParams& train = teeth.servo().train;
  const auto compliance = models::ComplianceOf(train, models::Mesh::kMotorLoad);
  EXPECT_TRUE(compliance.has_value());
  const double eps = compliance->contact_ratio;
  EXPECT_GT(eps, 1.0);
  EXPECT_LT(eps, 2.0);
  const double s = 0.5 * (eps - 1.0);  // mid two-pair zone: pairs at s and s + 1 base pitches
  const double share = PairStiffnessShare(s, eps) + PairStiffnessShare(s + 1.0, eps);
  const double r_b2 = train.load_gear.base_radius_m();
  return {train.motor_load.backlash_rad, compliance->damping_time_s,
          compliance->pair_N_per_m * share * r_b2 * r_b2, compliance->mesh_N_per_m * r_b2 * r_b2};
}

// servo_pid_backlash.yaml with the teeth's play and an elastic contact of stiffness k.
ScenarioConfig Elastic(const Mesh& mesh, double k, const char* damper,
                       const std::vector<std::string>& case_sets) {
  const double dt = 1e-5;
  std::vector<std::string> sets = case_sets;
  sets.push_back(
      fmt::format("plant.meshes.motor_load={{backlash_deg: {:.17g}, law: elastic, damper: {}, "
                  "stiffness_Nm_per_rad: {:.17g}, damping_Nm_s_per_rad: {:.17g}}}",
                  RadToDeg(mesh.play_rad), damper, k, (mesh.tau_s + dt) * k));
  sets.push_back(fmt::format("simulation.physics_step_s={}", dt));
  return LoadScene("servo_pid_backlash.yaml", sets);
}

// Over the last second: the load's peak to peak, and the tooth pairs recorded while in contact.
struct Window {
  double peak_to_peak_deg = 0.0;
  std::vector<double> pairs_in_contact;
};

Window LastSecond(const RunResult& r, double from_s) {
  const std::vector<double>& t = r.recorder.times();
  const std::vector<double> y = r.recorder.Column("y_deg");
  std::vector<double> contact, pairs;
  const auto& names = r.recorder.names();
  if (std::find(names.begin(), names.end(), "motor_load.tooth_pairs") != names.end()) {
    contact = r.recorder.Column("motor_load.contact");
    pairs = r.recorder.Column("motor_load.tooth_pairs");
  }
  Window w;
  double low = 1e300, high = -1e300;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < from_s) continue;
    low = std::min(low, y[i]);
    high = std::max(high, y[i]);
    if (!pairs.empty() && contact[i] != 0.0) w.pairs_in_contact.push_back(pairs[i]);
  }
  w.peak_to_peak_deg = high - low;
  return w;
}

TEST(CompliantTeethVsElasticTest, KickedHuntingIsTheKelvinVoigtContactOfTheTwoPairStiffness) {
  const ScenarioConfig teeth_config =
      LoadScene("servo_pid_teeth.yaml", Joined(kPolyamideTeeth, kKickedHunting));
  const Mesh mesh = MeshOf(teeth_config);
  const Window teeth = LastSecond(RunScenario(teeth_config), 2.0);
  const Window linear =
      LastSecond(RunScenario(Elastic(mesh, mesh.two_pairs, "linear", kKickedHunting)), 2.0);
  const Window capped =
      LastSecond(RunScenario(Elastic(mesh, mesh.two_pairs, "capped", kKickedHunting)), 2.0);
  const Window mean =
      LastSecond(RunScenario(Elastic(mesh, mesh.mean, "linear", kKickedHunting)), 2.0);
  std::printf("hunting pp: teeth %.5f, linear %.5f, capped %.5f, mean stiffness %.5f deg\n",
              teeth.peak_to_peak_deg, linear.peak_to_peak_deg, capped.peak_to_peak_deg,
              mean.peak_to_peak_deg);
  // The premise: every impact of the cycle is in the two-pair zone.
  ASSERT_FALSE(teeth.pairs_in_contact.empty());
  for (double pairs : teeth.pairs_in_contact) ASSERT_EQ(pairs, 2.0);
  EXPECT_NEAR(teeth.peak_to_peak_deg / linear.peak_to_peak_deg, 1.0, 5e-3);
  // What the tolerance tells apart: the capped damper and the mean stiffness miss it.
  EXPECT_GT(std::abs(capped.peak_to_peak_deg / teeth.peak_to_peak_deg - 1.0), 5e-3);
  EXPECT_GT(std::abs(mean.peak_to_peak_deg / teeth.peak_to_peak_deg - 1.0), 2e-2);
}

TEST(CompliantTeethVsElasticTest, PidStepIsTheKelvinVoigtContactOfTheTwoPairStiffness) {
  const ScenarioConfig teeth_config =
      LoadScene("servo_pid_teeth.yaml", Joined(kPolyamideTeeth, kStep));
  const Mesh mesh = MeshOf(teeth_config);
  const RunResult teeth = RunScenario(teeth_config);
  const RunResult linear = RunScenario(Elastic(mesh, mesh.two_pairs, "linear", kStep));
  const RunResult mean = RunScenario(Elastic(mesh, mesh.mean, "linear", kStep));
  std::printf("step: overshoot %.4f / %.4f / %.4f %%, IAE %.7g / %.7g / %.7g\n",
              teeth.metrics.overshoot_pct, linear.metrics.overshoot_pct, mean.metrics.overshoot_pct,
              teeth.metrics.iae, linear.metrics.iae, mean.metrics.iae);
  // The premise: once the load is near its set point (after 1.2 s) its impacts are two-pair.
  const Window settled = LastSecond(teeth, 1.2);
  ASSERT_FALSE(settled.pairs_in_contact.empty());
  for (double pairs : settled.pairs_in_contact) ASSERT_EQ(pairs, 2.0);
  EXPECT_GT(linear.metrics.overshoot_pct, 1.0);  // a step that overshoots: the test can fail
  EXPECT_NEAR(teeth.metrics.overshoot_pct, linear.metrics.overshoot_pct, 0.25);
  EXPECT_NEAR(teeth.metrics.iae / linear.metrics.iae, 1.0, 1e-3);
  EXPECT_NEAR(teeth.metrics.ise / linear.metrics.ise, 1.0, 1e-3);
  // The mean stiffness's IAE is further off than the tolerance.
  EXPECT_GT(std::abs(mean.metrics.iae / teeth.metrics.iae - 1.0), 2e-3);
}

}  // namespace
}  // namespace gearsim::sim
