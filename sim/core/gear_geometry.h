#pragma once
// Involute spur gears: the one home of their geometry. The physics builds its tooth collision
// shapes from these outlines and the renderer draws the same outlines, so what is drawn is what
// collides. It lives in the core because models and render, which must not know each other, both
// need it (as with the snapshot). SI throughout: metres and radians.
//
// Notation (ISO 21771): z teeth, m module, alpha pressure angle, x profile shift coefficient,
// h_a* and h_f* addendum and dedendum coefficients, inv(a) = tan(a) - a.

#include <array>
#include <string>
#include <vector>

namespace gearsim {

/// inv(a) = tan(a) - a.
double Involute(double angle_rad);
/// The angle whose involute function is `value` (Newton's method; value in [0, 1]).
double InverseInvolute(double value);

/// The cutting data of one wheel.
struct InvoluteWheel {
  int teeth = 40;
  double module_m = 0.5e-3;
  double pressure_angle_rad = 0.3490658503988659;  // 20 deg
  double face_width_m = 4e-3;
  double addendum_coefficient = 1.0;   // h_a*
  double dedendum_coefficient = 1.25;  // h_f*
  double profile_shift = 0.0;          // x
  double thinning_m = 0.0;             // removed from the tooth's circular thickness at r
  /// The wheel as made (ISO 1328-1, gear_errors.h): its toothed ring's centre sits
  /// eccentricity_m() = runout_m / 2 off the axis of rotation, towards runout_phase_rad in the
  /// wheel's frame (tooth 0 on +x), and tooth k is moved along the reference circle by
  /// tooth_position_m[k] (the running sum of the single pitch deviations; empty: every tooth in
  /// its place). Zero errors are the drawing.
  double runout_m = 0.0;
  double runout_phase_rad = 0.0;
  std::vector<double> tooth_position_m;

  double reference_radius_m() const { return 0.5 * module_m * teeth; }  // r = m z / 2
  double base_radius_m() const;                                         // r cos(alpha)
  double tip_radius_m() const;                                          // r + m (h_a* + x)
  double root_radius_m() const;                                         // r - m (h_f* - x)
  double angular_pitch_rad() const;                                     // 2 pi / z
  double eccentricity_m() const { return 0.5 * runout_m; }
  /// Where tooth k's centreline points in the wheel's frame: k 2 pi / z + its position error / r.
  double ToothAngle(int k) const;
  /// The toothed ring's centre in the wheel's frame: e (cos phase, sin phase).
  std::array<double, 2> RingCentre() const;
  /// Circular tooth thickness at the reference circle: m (pi/2 + 2 x tan(alpha)) - thinning.
  double reference_thickness_m() const;
  /// Half the tooth's angular thickness at radius R >= r_b:
  ///   psi(R) = s / (2 r) + inv(alpha) - inv(alpha_R),  cos(alpha_R) = r_b / R.
  double HalfThicknessAngle(double radius_m) const;
  /// Circular tooth thickness at radius R: 2 R psi(R).
  double ThicknessAt(double radius_m) const {
    return 2.0 * radius_m * HalfThicknessAngle(radius_m);
  }

  /// Throws std::invalid_argument naming the field (prefix, e.g. "gears.motor") when the tooth
  /// cannot be cut: pointed tip, thinning beyond the thickness, shift out of range.
  void Validate(const std::string& name) const;

  bool operator==(const InvoluteWheel&) const = default;
};

/// The outline of one tooth, centred on the +x axis, counter-clockwise from the root at the
/// negative-angle side: the root point on the root circle, the radial flank below the base circle
/// (if any), `flank_samples` chords of the involute, the tip land, and back down the other flank.
/// `inset_m` moves every flank inward along its normal (an involute of the same base circle,
/// turned by inset / r_b) and the tip down by inset: for collision shapes whose margin adds it
/// back.
std::vector<std::array<double, 2>> ToothOutline(const InvoluteWheel& wheel, int flank_samples,
                                                double inset_m = 0.0);

/// The radii of the flank samples of ToothOutline, from the form circle (where the involute
/// begins: the base circle, or the root circle if it lies outside) to the tip circle less inset.
std::vector<double> FlankRadii(const InvoluteWheel& wheel, int flank_samples, double inset_m);

/// The largest distance of the true involute flank from the chords of ToothOutline: the polygon
/// lies inside the tooth by at most this (the flank is convex), which makes a polygonal mesh's
/// play larger than the involute one.
double FlankChordError(const InvoluteWheel& wheel, int flank_samples);

/// One tooth as the exact convex region it is (the involute flanks, the tip arc, the radial feet
/// down to the root circle), centred on the +x axis, its flanks moved inward by `inset_m` as
/// ToothOutline does. Support(d) is the point of the region farthest along d: the flank point
/// whose normal is d (the involute's normal at roll t is at angle psi_b - t + pi/2, psi_b the half
/// angle at the base circle), the tip arc's point, or a corner. Bullet's GJK needs nothing else to
/// find the distance between two such teeth, so contacts are between true involutes.
class ToothProfile {
 public:
  ToothProfile(const InvoluteWheel& wheel, double inset_m);
  std::array<double, 2> Support(double dx, double dy) const;
  double tip_radius_m() const { return tip_radius_; }

 private:
  std::array<double, 2> Flank(double roll, double side) const;
  double base_radius_, base_half_angle_, roll_form_, roll_tip_, tip_radius_, tip_half_angle_;
  double cos_tip_half_angle_ = 1.0;
  std::array<std::array<std::array<double, 2>, 2>, 2> normal_range_{};  // per flank: from, to
  std::vector<std::array<double, 2>> corners_;
};

/// The whole wheel, counter-clockwise, tooth k centred at angle k 2 pi / z: per tooth the root
/// land from the middle of the space before it, then ToothOutline.
std::vector<std::array<double, 2>> WheelOutline(const InvoluteWheel& wheel, int flank_samples);

/// Two wheels in mesh at the centre distance a = a_0 + error, where a_0 is the centre distance at
/// which the untinned wheels would mesh without play:
///   inv(alpha_w0) = inv(alpha) + 2 tan(alpha) (x_1 + x_2) / (z_1 + z_2),
///   a_0 = (r_1 + r_2) cos(alpha) / cos(alpha_w0).
/// At a the operating pressure angle is cos(alpha_w) = (r_b1 + r_b2) / a, the operating pitch
/// radii r_wi = r_bi / cos(alpha_w), and the circumferential backlash on them is
///   j_wt = 2 pi r_w1 / z_1 - s_w1 - s_w2,  s_wi = 2 r_wi psi_i(r_wi)
/// (exact for involute flanks; for small changes j_wt ~ thinning_1 + thinning_2 + 2 da tan(alpha)).
struct MeshGeometry {
  double nominal_centre_distance_m = 0.0;  // a_0
  double centre_distance_m = 0.0;          // a
  double operating_pressure_angle_rad = 0.0;
  std::array<double, 2> operating_radius_m{};
  double circumferential_backlash_m = 0.0;  // j_wt, on the operating pitch circles
  double normal_backlash_m = 0.0;           // j_n = j_wt cos(alpha_w), along the line of action
  double play_at_driven_rad = 0.0;          // j_wt / r_w2: the play as an angle of wheel 2
  double contact_ratio =
      0.0;  // (sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a sin(alpha_w)) / p_b
  double base_pitch_m = 0.0;  // p_b = pi m cos(alpha)
  // The addendum contact ratios: the path of contact from the pitch point to wheel i's tip
  // circle, in base pitches, (sqrt(r_ai^2 - r_bi^2) - r_bi tan(alpha_w)) / p_b; they add up to
  // the contact ratio.
  std::array<double, 2> addendum_contact_ratio{};
};

/// `name` (e.g. "meshes.motor_load") prefixes the errors: different modules or pressure angles,
/// tips that would reach the other wheel's root or below its base circle (interference), a
/// contact ratio below 1, a negative backlash (the teeth would jam).
MeshGeometry MeshOf(const InvoluteWheel& driver, const InvoluteWheel& driven,
                    double centre_distance_error_m, const std::string& name);

/// The tooth thinning that gives a play of `play_rad` at the driven wheel when put on one wheel
/// of the mesh alone (the other keeps its own thinning), at the given centre distance error.
double ThinningForPlay(const InvoluteWheel& driver, const InvoluteWheel& driven,
                       double centre_distance_error_m, double play_rad, bool thin_the_driver);

}  // namespace gearsim
