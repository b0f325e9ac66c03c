#pragma once
// A spur mesh under load: the tooth stiffness of ISO 6336-1 (method B), how the simulation
// spreads it along the path of contact, and the tooth loss factor of a mesh with Coulomb friction
// on the flanks. The geometry is gear_geometry.h's; the teeth law (models/servo/tooth_contact.h)
// puts these on its contacts. SI throughout, except the stiffnesses, which ISO gives per mm of
// face width per um of deflection along the line of action: N/(mm um), 1e9 N/m^2.

#include "sim/core/gear_geometry.h"

namespace gearsim {

/// One N/(mm um), the unit of ISO's stiffnesses, in N/m^2.
inline constexpr double kNPerMmUm_in_Pa = 1e9;

/// ISO 6336-1's reference modulus of elasticity (steel on steel), Pa.
inline constexpr double kIso6336SteelModulus_Pa = 206e9;

/// ISO 6336-1:2006, 9.3 (method B), for a spur pair of solid wheels (no helix, cos(beta) = 1):
///   q'    = C1 + C2 / z_1 + C3 / z_2 + C4 x_1 + C5 x_1 / z_1 + C6 x_2 + C7 x_2 / z_2
///           + C8 x_1^2 + C9 x_2^2                      (mm um / N, the least flexibility)
///   C1..C9 = 0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182
///   c'_th = 1 / q'
///   C_M   = 0.8 (the theoretical model's correction), C_R = 1 (solid blanks)
///   C_B   = [1 + 0.5 (1.2 - h_fP / m)] [1 - 0.02 (20 deg - alpha_P)], the mean of the two wheels'
///           (h_fP / m the basic rack's dedendum coefficient, alpha_P its pressure angle in deg)
///   E_r   = E / 206 GPa, E = 2 E_1 E_2 / (E_1 + E_2)
///   c'    = E_r c'_th C_M C_R C_B                        (the single stiffness)
///   c_ga  = c' (0.75 epsilon_alpha + 0.25)               (the mesh stiffness)
/// ISO lowers both by (F_t / b / 100 N/mm)^0.25 below a specific load of 100 N/mm; the contacts
/// here are linear springs, so that factor is not applied (docs/model.md, "Tooth compliance").
struct Iso6336Stiffness {
  double flexibility_mm_um_per_N = 0.0;  // q'
  double theoretical_N_per_mm_um = 0.0;  // c'_th
  double correction = 0.8;               // C_M
  double blank = 1.0;                    // C_R
  double basic_rack = 0.0;               // C_B
  double modulus_ratio = 1.0;            // E_r
  double single_N_per_mm_um = 0.0;       // c'
  double mesh_N_per_mm_um = 0.0;         // c_gamma_alpha
};
Iso6336Stiffness Iso6336MethodB(const InvoluteWheel& driver, const InvoluteWheel& driven,
                                double contact_ratio, double driver_modulus_Pa,
                                double driven_modulus_Pa);

/// The stiffness of one tooth pair at s base pitches along its path of contact (0 <= s <=
/// epsilon), as a share of c': c' between the lowest and highest points of single contact, falling
/// linearly to 0.75 c' at the path's ends over the double-contact zones (length epsilon - 1 each):
///   k(s) / c' = min(1, 0.75 + 0.25 min(s, epsilon - s) / (epsilon - 1)).
/// Summed over the pairs in contact this gives c' where one pair carries and 1.75 c' where two do
/// (for 1 <= epsilon <= 2), whose mean over a base pitch is ISO's c' (0.75 epsilon + 0.25).
double PairStiffnessShare(double s, double contact_ratio);

/// The mean over a base pitch of the summed PairStiffnessShare of the pairs in contact, i.e. its
/// integral along one pair's path: 0.75 epsilon + 0.25 for epsilon <= 2, and
/// 0.75 epsilon + epsilon^2 / (16 (epsilon - 1)) above, where the ramps meet.
double MeshStiffnessShare(double contact_ratio);

/// The tooth loss factor of a spur mesh with the load shared equally by two pairs (Ohlendorf):
///   H_v = pi (1 / z_1 + 1 / z_2) (1 - epsilon + epsilon_1^2 + epsilon_2^2)
/// with epsilon_i the addendum contact ratios; with a Coulomb coefficient mu on the flanks the mesh
/// loses the share mu H_v of the power it carries (efficiency 1 - mu H_v).
double OhlendorfLossFactor(const MeshGeometry& mesh, int driver_teeth, int driven_teeth);

}  // namespace gearsim
