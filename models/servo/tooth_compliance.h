#pragma once
// What a compliant teeth mesh's contacts carry (docs/model.md, "Tooth compliance"): ISO 6336-1's
// single stiffness c' (or the one given) spread along the path of contact (PairStiffnessShare),
// a damping proportional to it that gives the mesh's own mode its damping ratio, and what that
// mode's frequency asks of the physics step.

#include <optional>

#include "models/servo/gear_train_params.h"

namespace gearsim::models {

struct MeshCompliance {
  double contact_ratio = 0.0;
  double single_N_per_mm_um = 0.0;  // c', one pair between the points of single contact
  double mesh_N_per_mm_um = 0.0;    // the mean over a mesh cycle, c' MeshStiffnessShare(epsilon)
  double face_width_m = 0.0;        // b, the narrower wheel's
  double pair_N_per_m = 0.0;        // c' b
  double mesh_N_per_m = 0.0;        // the mean, c_gamma_alpha b
  // sqrt(c_gamma_alpha b / m_red) / (2 pi), m_red the two sides' inertias along the line of
  // action.
  double natural_frequency_Hz = 0.0;
  // A pair's damping is this times its stiffness (stiffness-proportional): 2 zeta / w_n, which
  // gives the mesh's mode at the mean stiffness the damping ratio zeta.
  double damping_time_s = 0.0;
  double damping_ratio = 0.0;  // zeta
  double WnDt(double physics_step_s) const;
  /// The damping ratio the implicit contact adds to the mesh's mode (docs/model.md, "Tooth
  /// compliance"): backward Euler turns an undamped mode by atan(x) and shrinks it by
  /// sqrt(1 + x^2) per step, x = w_n dt, a ratio of ln(1 + x^2) / (2 atan x), about x / 2.
  double NumericalDampingRatio(double physics_step_s) const;
  /// The step resolves the mode when that is at most a tenth of zeta: w_n dt <= about zeta / 5
  /// (never for zeta = 0).
  bool Resolves(double physics_step_s) const;
  double ResolvingStep_s() const;  // zeta / (5 w_n)
};

/// Empty for a rigid or lumped mesh.
std::optional<MeshCompliance> ComplianceOf(const GearTrainParams& params, Mesh mesh);

}  // namespace gearsim::models
