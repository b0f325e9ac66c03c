#pragma once
// Wheels as made: the tolerances of an ISO 1328-1 flank tolerance class, a seeded pattern of
// single pitch deviations within one, and what runout does to a mesh's play along the revolution.
// The errors themselves are fields of InvoluteWheel (gear_geometry.h), so the collision shapes
// and the renderer place each tooth alike. SI throughout.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/core/gear_geometry.h"

namespace gearsim {

/// The tolerances of ISO 1328-1:2013's flank tolerance class A (1 to 11) for a wheel of normal
/// module m_n and reference diameter d (both in mm in the formulas, results in um), each the
/// class-5 value times the step factor sqrt(2)^(A - 5):
///   single pitch       f_pT = (0.001 d + 0.4 m_n + 5) sqrt(2)^(A-5)
///   cumulative pitch   F_pT = (0.002 d + 0.55 sqrt(d) + 0.7 m_n + 12) sqrt(2)^(A-5)
///   runout             F_rT = 0.9 F_pT
/// rounded as the standard rounds: to 0.1 um below 5 um, to 0.5 um from 5 to 10 um, to 1 um above.
struct Iso1328Tolerances {
  int grade = 0;
  double single_pitch_m = 0.0, cumulative_pitch_m = 0.0, runout_m = 0.0;
};
Iso1328Tolerances Iso1328(int grade, double module_m, double reference_diameter_m);
/// ISO 1328-1:2013's rounding of a tolerance in um.
double Iso1328Rounded(double value_um);

/// The position of each of `teeth` teeth along the reference circle (m) for single pitch
/// deviations within +-limit_m: f_pt,k drawn uniform in [-limit, limit] (mt19937_64 seeded by
/// `seed`), their mean removed so the pitches close the circle, scaled back inside the limit if
/// that pushed one out; tooth 0 stays in place and tooth k sits at f_pt,0 + ... + f_pt,k-1.
/// Empty for a limit of 0.
std::vector<double> PitchPattern(int teeth, double limit_m, std::uint64_t seed);

/// The single pitch deviations of a pattern: f_pt,k = position[k+1] - position[k] (cyclic).
std::vector<double> SinglePitchDeviations(const std::vector<double>& position_m);

/// One mesh's play at one place of the revolution.
struct PlayAtAngle {
  double driven_angle_rad = 0.0;
  double centre_distance_change_m = 0.0;  // of the toothed rings, from their eccentricities
  double play_rad = 0.0;                  // at the driven wheel
};

/// The play of a mesh over one revolution of the driven wheel at `samples` equal steps, from the
/// runout and the pitch deviations of both wheels, as the play probe sees it: the driven wheel held
/// at theta, the driver turned through the gap. Each ring's centre is off its wheel's by the
/// eccentricity, at world angle phi_i plus the wheel's turn (phi_i the wheel's phase plus its
/// runout phase; the driver at -x of the driven wheel, turning the other way at z_2 / z_1); at each
/// stop the wheels are perfect involutes on the line through the rings' centres, at their distance
/// (MeshOf's exact relation: for small da the backlash j_wt changes by about 2 da tan(alpha_w)),
/// the driver's turn at the stop found as a fixed point (the rings move with it). So the play moves
/// with the centre distance, and with the driver's runout also because its teeth cross the line of
/// centres as it turns through the gap (to first order 2 e_1 delta sin(alpha_w) sin(psi_1) / r_b2,
/// delta the driver's half turn across the gap). Pitch deviations move the stop tooth by tooth:
/// each side stops at the first pair to touch, a pair on the path of contact where its teeth's
/// positions put it (a tooth moved by f along its reference circle is its wheel turned by f / r),
/// or a pair off the path at a tip corner (EccentricMesh::FirstTouch). Throws
/// std::invalid_argument where the teeth would jam, naming the place.
std::vector<PlayAtAngle> PlayAlongRevolution(const InvoluteWheel& driver,
                                             const InvoluteWheel& driven,
                                             double centre_distance_error_m,
                                             double driver_phase_rad, double driven_phase_rad,
                                             int samples, const std::string& name);
/// The same relation at the given angles of the driven wheel's turn (rad, any value: a turn of
/// the driven wheel is theta, the driver's -theta z_2 / z_1).
std::vector<PlayAtAngle> PlayAtDrivenAngles(const InvoluteWheel& driver,
                                            const InvoluteWheel& driven,
                                            double centre_distance_error_m, double driver_phase_rad,
                                            double driven_phase_rad,
                                            const std::vector<double>& driven_angles_rad,
                                            const std::string& name);

}  // namespace gearsim
