// Compliant teeth and friction on the flanks against the textbook, each expectation derived
// here: the static deflection under load from ISO 6336-1's single stiffness, one pair against
// two, the mean against the mesh stiffness c_gamma_alpha, and the efficiency against the tooth
// loss factor of the sliding along the line of action.

#include "models/servo/tooth_compliance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "models/servo/mesh_load_probe.h"

namespace gearsim::models {
namespace {

constexpr double kDt_s = 1e-4;
constexpr double kTorque_Nm = 0.1;  // on the load gear: F = T / r_b = 10.6 N, 2.7 N/mm

GearTrainParams CompliantTrain(double friction = 0.0) {
  GearTrainParams p;
  p.motor_load.law = ContactLaw::kTeeth;
  p.motor_gear.thinning_m = 0.17e-3;
  p.motor_load.backlash_rad = MeshGeometryOf(p, Mesh::kMotorLoad).play_at_driven_rad;
  p.motor_load.tooth_stiffness = ToothStiffness::kIso6336;
  p.motor_load.tooth_friction = friction;
  return p;
}

// Where one pair carries, the deflection's plateau (a pair that engages early under load, tip
// corner first, off the path of contact and so not counted, can only lower it); where two carry,
// their median.
double OnePairDeflection(const LoadedMesh& m) {
  double most = 0.0;
  for (const auto& s : m.samples) {
    if (s.pairs == 1) most = std::max(most, s.deflection_m);
  }
  return most;
}

double TwoPairDeflection(const LoadedMesh& m) {
  std::vector<double> two;
  for (const auto& s : m.samples) {
    if (s.pairs == 2) two.push_back(s.deflection_m);
  }
  if (two.empty()) return 0.0;
  std::nth_element(two.begin(), two.begin() + two.size() / 2, two.end());
  return two[two.size() / 2];
}

// A pair of the shipped wheels (ISO: c' = 13.55 N/(mm um)) under F along the line of action
// deflects F / (c' b) where it carries alone and F / (1.75 c' b) where two share it (each pair's
// stiffness falls linearly to 0.75 c' at the ends of its path, so two sum to 1.75 c'). The static
// transmission error swings between the two, and its mean over a mesh cycle is F times the mean
// of 1 / k: of the zones' lengths 2 - epsilon and epsilon - 1, and no lower than F / (c_ga b),
// which is what the arithmetic mean of k gives, by the harmonic-arithmetic inequality.
TEST(ToothComplianceTest, StaticDeflectionIsTheLoadOverIsosStiffness) {
  const GearTrainParams p = CompliantTrain();
  const auto c = ComplianceOf(p, Mesh::kMotorLoad);
  ASSERT_TRUE(c.has_value());
  const double eps = c->contact_ratio;
  EXPECT_NEAR(c->mesh_N_per_mm_um, c->single_N_per_mm_um * (0.75 * eps + 0.25), 1e-12);
  const LoadedMesh m = MeasureLoadedMesh(p, Mesh::kMotorLoad, kTorque_Nm, kDt_s);
  const double force = kTorque_Nm / p.load_gear.base_radius_m();
  EXPECT_DOUBLE_EQ(m.force_N, force);
  const double single = force / c->pair_N_per_m, two = single / 1.75;
  // GJK's distances and the implicit spring's static balance: observed within 4e-4.
  EXPECT_NEAR(OnePairDeflection(m), single, 1e-3 * single);
  EXPECT_NEAR(TwoPairDeflection(m), two, 1e-3 * two);
  EXPECT_GT(OnePairDeflection(m), TwoPairDeflection(m));  // one pair is the softer mesh
  // Peak to peak: the two zones; the pair engaging early at 0.75 c' adds at most 1 %.
  EXPECT_NEAR(m.te_peak_to_peak_m, single - two, 0.01 * (single - two));
  // The mean: between F / (c_ga b) and the ideal zones' harmonic mean; a pair engaging before
  // the path of contact (its tip corner meets the loaded flank) shortens the single zone, so
  // the reading lies between the two. For epsilon = 1.7135 they are 6.2 % apart.
  const double harmonic = single * ((2.0 - eps) + (eps - 1.0) / 1.75);
  const double arithmetic = force / c->mesh_N_per_m;
  EXPECT_GT(m.mean_deflection_m, arithmetic);
  EXPECT_LT(m.mean_deflection_m, harmonic);
  EXPECT_NEAR(m.mean_deflection_m / arithmetic - 1.0, 0.0, harmonic / arithmetic - 1.0);
}

// The same of the load-sensor mesh, where the load gear drives (the sensor gear held): one pair
// and two under F = T / r_b of the load gear, on a 30-tooth sensor gear (ISO's q' then differs).
TEST(ToothComplianceTest, TheLoadSensorMeshDeflectsTheSameWay) {
  GearTrainParams p;
  p.load_sensor.law = ContactLaw::kTeeth;
  p.sensor_gear.teeth = 30;
  p.sensor_gear.thinning_m = 0.1e-3;
  p.load_sensor.backlash_rad = MeshGeometryOf(p, Mesh::kLoadSensor).play_at_driven_rad;
  p.load_sensor.tooth_stiffness = ToothStiffness::kIso6336;
  const auto c = ComplianceOf(p, Mesh::kLoadSensor);
  ASSERT_TRUE(c.has_value());
  const LoadedMesh m = MeasureLoadedMesh(p, Mesh::kLoadSensor, kTorque_Nm, kDt_s);
  const double single = kTorque_Nm / p.load_gear.base_radius_m() / c->pair_N_per_m;
  EXPECT_NEAR(OnePairDeflection(m), single, 1e-3 * single);
  EXPECT_NEAR(TwoPairDeflection(m), single / 1.75, 1e-3 * single / 1.75);
  EXPECT_NEAR(m.efficiency, 1.0, 1e-4);
}

// Rigid teeth give way by nothing the probe can see: the reference it subtracts.
TEST(ToothComplianceTest, RigidTeethDoNotDeflect) {
  GearTrainParams p = CompliantTrain();
  p.motor_load.tooth_stiffness = ToothStiffness::kRigid;
  const LoadedMesh m = MeasureLoadedMesh(p, Mesh::kMotorLoad, kTorque_Nm, kDt_s);
  EXPECT_EQ(m.mean_deflection_m, 0.0);
  EXPECT_EQ(m.te_peak_to_peak_m, 0.0);
}

// A pair at g from the pitch point slides at g (w_1 + w_2) and loses the share
// mu g (1 / r_b1 + 1 / r_b2) of what it carries; averaged over a mesh cycle with the load shared
// equally where two pairs carry, that is Ohlendorf's mu H_v. Compliant pairs share it by their
// stiffness instead (PairStiffnessShare: the pair nearer the end of its path, farther from the
// pitch point, carries less), which for these wheels gives 3.2 % less; a pair that engages early
// under load, tip corner first beyond the path's end, slides faster and adds some back. So the
// measured loss must lie between the two, and Ohlendorf's be within that bracket's width. A
// spring whose stiffness changes along the path is not quite conservative (k' delta^2 / 2 per
// metre rolled, about delta / p_b = 1e-4 of the power carried): the tolerance at mu = 0.
TEST(ToothComplianceTest, FrictionLosesTheToothLossFactor) {
  const GearTrainParams base = CompliantTrain();
  const MeshGeometry g = MeshGeometryOf(base, Mesh::kMotorLoad);
  const double eps = g.contact_ratio, start = -g.addendum_contact_ratio[1];
  const double lever = g.base_pitch_m * (1.0 / base.motor_gear.base_radius_m() +
                                         1.0 / base.load_gear.base_radius_m());
  constexpr int kSamples = 100000;
  double shared = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double x = (i + 0.5) / kSamples;
    double k_sum = 0.0, weighted = 0.0;
    for (double s = x; s <= eps; s += 1.0) {
      const double k = PairStiffnessShare(s, eps);
      k_sum += k;
      weighted += k * std::abs(start + s) * lever;
    }
    shared += weighted / k_sum / kSamples;
  }
  const double ohlendorf = OhlendorfLossFactor(g, base.motor_gear.teeth, base.load_gear.teeth);
  EXPECT_NEAR(shared / ohlendorf, 0.968, 0.001);
  constexpr double kEnergyTolerance = 1e-4;
  const double frictionless =
      MeasureLoadedMesh(base, Mesh::kMotorLoad, kTorque_Nm, kDt_s).efficiency;
  std::printf("no friction: efficiency %.6f\n", frictionless);
  EXPECT_NEAR(frictionless, 1.0, kEnergyTolerance);
  for (double mu : {0.05, 0.1, 0.2}) {
    SCOPED_TRACE(mu);
    const LoadedMesh m = MeasureLoadedMesh(CompliantTrain(mu), Mesh::kMotorLoad, kTorque_Nm, kDt_s);
    std::printf("mu %.2f: loses %.6f, H = %.5f (H_v %.5f)\n", mu, 1.0 - m.efficiency,
                (1.0 - m.efficiency) / mu, ohlendorf);
    EXPECT_GT(1.0 - m.efficiency, mu * shared - kEnergyTolerance);
    EXPECT_LT(1.0 - m.efficiency, mu * ohlendorf + kEnergyTolerance);
    EXPECT_NEAR(1.0 - m.efficiency, mu * ohlendorf, mu * (ohlendorf - shared) + kEnergyTolerance);
  }
}

}  // namespace
}  // namespace gearsim::models
