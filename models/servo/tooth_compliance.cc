#include "models/servo/tooth_compliance.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "models/servo/gear_train_indices.h"

namespace gearsim::models {
namespace {

using namespace train_indices;

}  // namespace

double MeshCompliance::WnDt(double physics_step_s) const {
  return 2.0 * std::numbers::pi * natural_frequency_Hz * physics_step_s;
}

double MeshCompliance::NumericalDampingRatio(double physics_step_s) const {
  const double x = WnDt(physics_step_s);
  return std::log1p(x * x) / (2.0 * std::atan(x));
}

bool MeshCompliance::Resolves(double physics_step_s) const {
  return NumericalDampingRatio(physics_step_s) <= 0.1 * damping_ratio;
}

double MeshCompliance::ResolvingStep_s() const {
  return damping_ratio / (5.0 * 2.0 * std::numbers::pi * natural_frequency_Hz);
}

std::optional<MeshCompliance> ComplianceOf(const GearTrainParams& params, Mesh mesh) {
  const MeshSpec& spec = params.mesh(mesh);
  if (!spec.compliant()) return std::nullopt;
  const Body driver = kMeshEnds[Index(mesh)].driver;
  const Body driven = kMeshEnds[Index(mesh)].driven;
  const GearSpec& w1 = params.gear(driver);
  const GearSpec& w2 = params.gear(driven);
  const MeshGeometry geometry = MeshGeometryOf(params, mesh);
  MeshCompliance c;
  c.contact_ratio = geometry.contact_ratio;
  if (spec.tooth_stiffness == ToothStiffness::kIso6336) {
    c.single_N_per_mm_um =
        Iso6336MethodB(w1, w2, c.contact_ratio, w1.youngs_modulus_Pa, w2.youngs_modulus_Pa)
            .single_N_per_mm_um;
  } else {
    c.single_N_per_mm_um = spec.tooth_single_stiffness_N_per_mm_um;
  }
  c.mesh_N_per_mm_um = c.single_N_per_mm_um * MeshStiffnessShare(c.contact_ratio);
  c.face_width_m = std::min(w1.face_width_m, w2.face_width_m);
  c.pair_N_per_m = c.single_N_per_mm_um * kNPerMmUm_in_Pa * c.face_width_m;
  c.mesh_N_per_m = c.mesh_N_per_mm_um * kNPerMmUm_in_Pa * c.face_width_m;
  // ReducedInertia is at the driven wheel's axis; along the line of action it is J / r_b2^2.
  const double reduced_mass_kg = params.ReducedInertia(mesh) / std::pow(w2.base_radius_m(), 2);
  const double wn = std::sqrt(c.mesh_N_per_m / reduced_mass_kg);
  c.natural_frequency_Hz = wn / (2.0 * std::numbers::pi);
  c.damping_time_s = 2.0 * spec.tooth_damping_ratio / wn;
  c.damping_ratio = spec.tooth_damping_ratio;
  return c;
}

}  // namespace gearsim::models
