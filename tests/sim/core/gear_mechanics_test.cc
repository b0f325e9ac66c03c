// A mesh under load: ISO 6336-1's stiffness worked by hand, the pair stiffness along the path
// summed over the pairs in contact against ISO's mesh stiffness, and the tooth loss factor
// against the sliding losses integrated over a mesh cycle.

#include "sim/core/gear_mechanics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <tuple>

#include "sim/core/units.h"

namespace gearsim {
namespace {

InvoluteWheel Wheel(int teeth, double shift = 0.0) {
  InvoluteWheel w;
  w.teeth = teeth;
  w.module_m = MmToM(0.5);
  w.profile_shift = shift;
  return w;
}

// ISO 6336-1:2006, 9.3, by hand for the shipped wheels (z = 40 : 40, x = 0, h_fP = 1.25 m,
// alpha_P = 20 deg, steel):
//   q'    = 0.04723 + 0.15551 / 40 + 0.25791 / 40 = 0.0575655 mm um / N
//   c'_th = 17.37151 N / (mm um)
//   C_B   = 1 + 0.5 (1.2 - 1.25) = 0.975
//   c'    = 17.37151 * 0.8 * 1 * 0.975 = 13.54978
//   epsilon = (2 sqrt(10.5^2 - 9.396926^2) - 20 sin(20 deg)) / (pi 0.5 cos(20 deg))
//           = (9.369692 - 6.840403) / 1.476066 = 1.713534 (mm)
//   c_ga  = c' (0.75 * 1.713534 + 0.25) = 20.80095
TEST(GearMechanicsTest, Iso6336StiffnessOfTheShippedWheelsWorkedByHand) {
  const MeshGeometry mesh = MeshOf(Wheel(40), Wheel(40), 0.0, "m");
  const Iso6336Stiffness c = Iso6336MethodB(Wheel(40), Wheel(40), mesh.contact_ratio, 206e9, 206e9);
  EXPECT_NEAR(c.flexibility_mm_um_per_N, 0.0575655, 1e-7);
  EXPECT_NEAR(c.theoretical_N_per_mm_um, 17.37151, 1e-4);
  EXPECT_DOUBLE_EQ(c.basic_rack, 0.975);
  EXPECT_NEAR(c.single_N_per_mm_um, 13.54978, 1e-4);
  EXPECT_NEAR(mesh.contact_ratio, 1.713534, 1e-6);
  EXPECT_NEAR(c.mesh_N_per_mm_um, 20.80095, 1e-4);
  // Shifted 17 : 60 (x = 0.3, -0.1) in polyamide against steel: every term of q' counts.
  //   q' = 0.04723 + 0.15551/17 + 0.25791/60 - 0.00635*0.3 - 0.11654*0.3/17 + 0.00193*0.1
  //        + 0.24188*0.1/60 + 0.00529*0.09 + 0.00182*0.01 = 0.0578050
  //   E = 2 * 3 * 206 / 209 GPa = 5.91388 GPa, E_r = 0.0287081
  const Iso6336Stiffness p = Iso6336MethodB(Wheel(17, 0.3), Wheel(60, -0.1), 1.5, 3e9, 206e9);
  EXPECT_NEAR(p.flexibility_mm_um_per_N, 0.0578050, 1e-7);
  EXPECT_NEAR(p.modulus_ratio, 0.0287081, 1e-7);
  EXPECT_NEAR(p.single_N_per_mm_um, 0.0287081 / 0.0578050 * 0.8 * 0.975, 1e-6);
  // A 25 deg basic rack with a 1.4 m dedendum: C_B = (1 - 0.1)(1 + 0.1) = 0.99.
  InvoluteWheel stub = Wheel(40);
  stub.pressure_angle_rad = 25.0 * std::numbers::pi / 180.0;
  stub.dedendum_coefficient = 1.4;
  EXPECT_NEAR(Iso6336MethodB(stub, stub, 1.5, 206e9, 206e9).basic_rack, 0.99, 1e-12);
}

// The pairs in contact at a place x of the mesh cycle (in base pitches) sit at x, x + 1, ...
// along the path [0, epsilon]: their summed stiffness is c' alone, 1.75 c' in two, and its mean
// over a cycle ISO's c' (0.75 epsilon + 0.25).
double SummedShare(double x, double eps) {
  double sum = 0.0;
  for (double s = x; s <= eps; s += 1.0) sum += PairStiffnessShare(s, eps);
  return sum;
}

TEST(GearMechanicsTest, PairStiffnessesAddUpToIsosMeshStiffness) {
  for (double eps : {1.0, 1.2, 1.5, 1.713534, 2.0, 2.3}) {
    SCOPED_TRACE(eps);
    constexpr int kSamples = 200000;
    double mean = 0.0;
    for (int i = 0; i < kSamples; ++i) mean += SummedShare((i + 0.5) / kSamples, eps);
    mean /= kSamples;
    EXPECT_NEAR(mean, MeshStiffnessShare(eps), 1e-6);
    if (eps <= 2.0) {
      EXPECT_NEAR(mean, 0.75 * eps + 0.25, 1e-6);
    }
    if (eps > 1.0 && eps < 2.0) {
      // One pair in the middle of the cycle's single zone, two at its start.
      EXPECT_DOUBLE_EQ(SummedShare(0.5 * (eps - 1.0 + 1.0), eps), 1.0);
      EXPECT_NEAR(SummedShare(0.3 * (eps - 1.0), eps), 1.75, 1e-12);
      EXPECT_DOUBLE_EQ(PairStiffnessShare(0.0, eps), 0.75);
      EXPECT_DOUBLE_EQ(PairStiffnessShare(eps, eps), 0.75);
    }
  }
}

// The sliding loss of a pair at g from the pitch point along the line of action: the flanks slide
// at g (w_1 + w_2), so it loses mu F g (w_1 + w_2) of the F r_b1 w_1 it carries, a share
// mu g (1 / r_b1 + 1 / r_b2). Averaged over a base pitch with the load split equally where two
// pairs carry it, that is mu H_v.
TEST(GearMechanicsTest, LossFactorIsTheSlidingLossOverAMeshCycle) {
  for (auto [z1, z2, shift, da] : {std::tuple{40, 40, 0.0, 0.0}, std::tuple{17, 60, 0.3, 0.0},
                                   std::tuple{40, 40, 0.0, 0.05}}) {
    SCOPED_TRACE(z1 * 100 + z2);
    const InvoluteWheel w1 = Wheel(z1, shift), w2 = Wheel(z2, -shift);
    const MeshGeometry mesh = MeshOf(w1, w2, MmToM(da), "m");
    const double pb = mesh.base_pitch_m, eps = mesh.contact_ratio;
    const double start = -mesh.addendum_contact_ratio[1];  // the driven wheel's tip, in pitches
    constexpr int kSamples = 200000;
    double loss = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      const double x = (i + 0.5) / kSamples;
      const int pairs = x + 1.0 <= eps ? 2 : 1;
      for (int k = 0; k < pairs; ++k) {
        const double g = std::abs(start + x + k) * pb;
        loss += g * (1.0 / w1.base_radius_m() + 1.0 / w2.base_radius_m()) / pairs;
      }
    }
    loss /= kSamples;
    EXPECT_NEAR(loss, OhlendorfLossFactor(mesh, z1, z2), 1e-6);
    EXPECT_NEAR(mesh.addendum_contact_ratio[0] + mesh.addendum_contact_ratio[1], eps, 1e-12);
  }
  // By hand for the shipped mesh (epsilon_1 = epsilon_2 = epsilon / 2 = 0.856767):
  //   H_v = pi (2 / 40) (1 - 1.713534 + 2 * 0.856767^2) = 0.118527
  const MeshGeometry shipped = MeshOf(Wheel(40), Wheel(40), 0.0, "m");
  EXPECT_NEAR(OhlendorfLossFactor(shipped, 40, 40), 0.118527, 2e-6);
}

}  // namespace
}  // namespace gearsim
