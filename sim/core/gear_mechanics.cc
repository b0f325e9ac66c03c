#include "sim/core/gear_mechanics.h"

#include <algorithm>
#include <array>
#include <numbers>

namespace gearsim {
namespace {

double BasicRackFactor(const InvoluteWheel& w) {
  const double alpha_deg = w.pressure_angle_rad * 180.0 / std::numbers::pi;
  return (1.0 + 0.5 * (1.2 - w.dedendum_coefficient)) * (1.0 - 0.02 * (20.0 - alpha_deg));
}

}  // namespace

Iso6336Stiffness Iso6336MethodB(const InvoluteWheel& driver, const InvoluteWheel& driven,
                                double contact_ratio, double driver_modulus_Pa,
                                double driven_modulus_Pa) {
  constexpr std::array<double, 9> c = {0.04723,  0.15551,  0.25791, -0.00635, -0.11654,
                                       -0.00193, -0.24188, 0.00529, 0.00182};
  const double z1 = driver.teeth, z2 = driven.teeth;
  const double x1 = driver.profile_shift, x2 = driven.profile_shift;
  Iso6336Stiffness s;
  s.flexibility_mm_um_per_N = c[0] + c[1] / z1 + c[2] / z2 + c[3] * x1 + c[4] * x1 / z1 +
                              c[5] * x2 + c[6] * x2 / z2 + c[7] * x1 * x1 + c[8] * x2 * x2;
  s.theoretical_N_per_mm_um = 1.0 / s.flexibility_mm_um_per_N;
  s.basic_rack = 0.5 * (BasicRackFactor(driver) + BasicRackFactor(driven));
  const double modulus =
      2.0 * driver_modulus_Pa * driven_modulus_Pa / (driver_modulus_Pa + driven_modulus_Pa);
  s.modulus_ratio = modulus / kIso6336SteelModulus_Pa;
  s.single_N_per_mm_um =
      s.modulus_ratio * s.theoretical_N_per_mm_um * s.correction * s.blank * s.basic_rack;
  s.mesh_N_per_mm_um = s.single_N_per_mm_um * (0.75 * contact_ratio + 0.25);
  return s;
}

double PairStiffnessShare(double s, double contact_ratio) {
  if (!(contact_ratio > 1.0)) return 1.0;
  const double from_end = std::clamp(std::min(s, contact_ratio - s), 0.0, contact_ratio);
  return std::min(1.0, 0.75 + 0.25 * from_end / (contact_ratio - 1.0));
}

double MeshStiffnessShare(double contact_ratio) {
  if (contact_ratio <= 2.0) return 0.75 * contact_ratio + 0.25;
  return 0.75 * contact_ratio + contact_ratio * contact_ratio / (16.0 * (contact_ratio - 1.0));
}

double OhlendorfLossFactor(const MeshGeometry& mesh, int driver_teeth, int driven_teeth) {
  const double e1 = mesh.addendum_contact_ratio[0], e2 = mesh.addendum_contact_ratio[1];
  return std::numbers::pi * (1.0 / driver_teeth + 1.0 / driven_teeth) *
         (1.0 - mesh.contact_ratio + e1 * e1 + e2 * e2);
}

}  // namespace gearsim
