#include "sim/core/gear_geometry.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/core/units.h"

namespace gearsim {
namespace {

std::array<double, 2> Polar(double radius, double angle) {
  return {radius * std::cos(angle), radius * std::sin(angle)};
}

double Square(double x) { return x * x; }

// Length of the line of action from the base circle's tangent point to the tip circle.
double TipRoll(const InvoluteWheel& w) {
  return std::sqrt(Square(w.tip_radius_m()) - Square(w.base_radius_m()));
}

// Where the involute flank begins: the base circle, or the root circle when it lies outside.
double FormRadius(const InvoluteWheel& w) { return std::max(w.root_radius_m(), w.base_radius_m()); }

// The kinematics of the pair at centre distance a_0 + error, without any check.
MeshGeometry Operating(const InvoluteWheel& a, const InvoluteWheel& b, double error_m) {
  const double alpha = a.pressure_angle_rad;
  const double inv_w0 = Involute(alpha) + 2.0 * std::tan(alpha) *
                                              (a.profile_shift + b.profile_shift) /
                                              (a.teeth + b.teeth);
  const double base_sum = a.base_radius_m() + b.base_radius_m();
  MeshGeometry g;
  g.nominal_centre_distance_m = base_sum / std::cos(InverseInvolute(inv_w0));
  g.centre_distance_m = g.nominal_centre_distance_m + error_m;
  g.operating_pressure_angle_rad = std::acos(std::min(1.0, base_sum / g.centre_distance_m));
  const double cos_w = std::cos(g.operating_pressure_angle_rad);
  g.operating_radius_m = {a.base_radius_m() / cos_w, b.base_radius_m() / cos_w};
  const double pitch_w = 2.0 * kPi * g.operating_radius_m[0] / a.teeth;
  g.circumferential_backlash_m =
      pitch_w - a.ThicknessAt(g.operating_radius_m[0]) - b.ThicknessAt(g.operating_radius_m[1]);
  return g;
}

}  // namespace

double Involute(double angle_rad) { return std::tan(angle_rad) - angle_rad; }

std::vector<double> FlankRadii(const InvoluteWheel& w, int flank_samples, double inset_m) {
  // Roll parameter t: R = r_b sqrt(1 + t^2), the involute's radius of curvature is r_b t and its
  // arc length r_b t^2 / 2. A chord of roll dt then bows r_b t dt^2 / 8 from the curve: spacing
  // the samples evenly in t^(3/2) makes that the same for every chord (4/9 of the largest bow of
  // an even spacing in t).
  const double r_base = w.base_radius_m();
  const double r_form = FormRadius(w);
  const double r_tip = w.tip_radius_m() - inset_m;
  const double u_form = std::pow(std::max(0.0, Square(r_form / r_base) - 1.0), 0.75);
  const double u_tip = std::pow(Square(r_tip / r_base) - 1.0, 0.75);
  std::vector<double> radii;
  for (int i = 0; i <= flank_samples; ++i) {
    const double t = std::pow(u_form + (u_tip - u_form) * i / flank_samples, 2.0 / 3.0);
    radii.push_back(r_base * std::sqrt(1.0 + t * t));
  }
  radii.front() = r_form;
  radii.back() = r_tip;
  return radii;
}

double FlankChordError(const InvoluteWheel& w, int flank_samples) {
  // Measured, not taken from the estimate above: the largest distance of the true flank from
  // the chords, each chord checked at 64 points of the involute between its ends.
  const auto radii = FlankRadii(w, flank_samples, 0.0);
  auto point = [&](double r) { return Polar(r, w.HalfThicknessAngle(r)); };
  double worst = 0.0;
  for (std::size_t i = 0; i + 1 < radii.size(); ++i) {
    const auto a = point(radii[i]), b = point(radii[i + 1]);
    const double dx = b[0] - a[0], dy = b[1] - a[1], length = std::hypot(dx, dy);
    for (int k = 1; k < 64; ++k) {
      const auto p = point(radii[i] + (radii[i + 1] - radii[i]) * k / 64.0);
      worst = std::max(worst, std::abs((p[0] - a[0]) * dy - (p[1] - a[1]) * dx) / length);
    }
  }
  return worst;
}

double InverseInvolute(double value) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw std::invalid_argument(fmt::format("inverse involute: {} is outside [0, 1]", value));
  }
  // inv(a) ~ a^3 / 3 near 0: a good start; Newton on inv(a) - value, inv'(a) = tan(a)^2.
  double a = std::cbrt(3.0 * value);
  for (int i = 0; i < 50; ++i) {
    const double t = std::tan(a);
    if (t == 0.0) return 0.0;
    const double step = (Involute(a) - value) / (t * t);
    a -= step;
    if (std::abs(step) <= 1e-16 * std::max(1.0, a)) break;
  }
  return a;
}

double InvoluteWheel::base_radius_m() const {
  return reference_radius_m() * std::cos(pressure_angle_rad);
}
double InvoluteWheel::tip_radius_m() const {
  return reference_radius_m() + module_m * (addendum_coefficient + profile_shift);
}
double InvoluteWheel::root_radius_m() const {
  return reference_radius_m() - module_m * (dedendum_coefficient - profile_shift);
}
double InvoluteWheel::angular_pitch_rad() const { return 2.0 * kPi / teeth; }
double InvoluteWheel::reference_thickness_m() const {
  return module_m * (0.5 * kPi + 2.0 * profile_shift * std::tan(pressure_angle_rad)) - thinning_m;
}

double InvoluteWheel::HalfThicknessAngle(double radius_m) const {
  const double alpha_r = std::acos(std::min(1.0, base_radius_m() / radius_m));
  return 0.5 * reference_thickness_m() / reference_radius_m() + Involute(pressure_angle_rad) -
         Involute(alpha_r);
}

void InvoluteWheel::Validate(const std::string& name) const {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(fmt::format("{}.{}", name, what));
  };
  if (teeth < 6) fail(fmt::format("teeth: must be >= 6, got {}", teeth));
  if (!(module_m > 0.0)) fail(fmt::format("module: must be > 0, got {}", module_m));
  if (!(face_width_m > 0.0)) fail(fmt::format("face_width: must be > 0, got {}", face_width_m));
  if (!(pressure_angle_rad >= DegToRad(10.0) && pressure_angle_rad <= DegToRad(35.0))) {
    fail(fmt::format("pressure_angle_rad: must be in [10, 35] deg, got {:g} deg",
                     RadToDeg(pressure_angle_rad)));
  }
  if (!(addendum_coefficient > 0.0 && dedendum_coefficient > addendum_coefficient)) {
    fail(fmt::format(
        "dedendum_coefficient: must exceed the addendum coefficient ({:g}) so that the tips "
        "clear the roots, got {:g}",
        addendum_coefficient, dedendum_coefficient));
  }
  if (!(root_radius_m() > 0.0)) {
    fail(fmt::format("profile_shift: the root circle would have a radius of {:.4g} mm",
                     MToMm(root_radius_m())));
  }
  if (!(thinning_m >= 0.0 && thinning_m < reference_thickness_m() + thinning_m)) {
    fail(fmt::format("thinning_m: must be in [0, {:.4g}) mm (the tooth's thickness), got {:g} mm",
                     MToMm(reference_thickness_m() + thinning_m), MToMm(thinning_m)));
  }
  const double tip_thickness = ThicknessAt(tip_radius_m());
  if (!(tip_thickness > 0.0)) {
    fail(
        fmt::format("thinning_m: the teeth would come to a point below the tip circle (tip "
                    "thickness {:.4g} mm); "
                    "thin less or shift the profile less",
                    MToMm(tip_thickness)));
  }
}

std::vector<std::array<double, 2>> ToothOutline(const InvoluteWheel& w, int flank_samples,
                                                double inset_m) {
  const double r_base = w.base_radius_m(), r_root = w.root_radius_m();
  const double r_form = FormRadius(w);
  const double r_tip = w.tip_radius_m() - inset_m;
  const double turn = inset_m / r_base;  // an involute moved along its normal by d turns by d/r_b
  auto half = [&](double r) { return w.HalfThicknessAngle(r) - turn; };
  const auto radii = FlankRadii(w, flank_samples, inset_m);
  std::vector<std::array<double, 2>> outline;
  if (r_root < r_form) outline.push_back(Polar(r_root, -half(r_form)));
  for (double r : radii) outline.push_back(Polar(r, -half(r)));
  // The tip land, an arc: two inner points keep its chords within r_a (1 - cos(psi_a / 3)).
  const double tip_half = half(r_tip);
  for (double f : {-1.0 / 3.0, 1.0 / 3.0}) outline.push_back(Polar(r_tip, f * tip_half));
  for (auto it = radii.rbegin(); it != radii.rend(); ++it) outline.push_back(Polar(*it, half(*it)));
  if (r_root < r_form) outline.push_back(Polar(r_root, half(r_form)));
  return outline;
}

ToothProfile::ToothProfile(const InvoluteWheel& w, double inset_m)
    : base_radius_(w.base_radius_m()),
      base_half_angle_(w.HalfThicknessAngle(w.base_radius_m()) - inset_m / w.base_radius_m()),
      roll_form_(std::sqrt(std::max(0.0, Square(FormRadius(w) / w.base_radius_m()) - 1.0))),
      roll_tip_(std::sqrt(Square((w.tip_radius_m() - inset_m) / w.base_radius_m()) - 1.0)),
      tip_radius_(w.tip_radius_m() - inset_m),
      tip_half_angle_(w.HalfThicknessAngle(w.tip_radius_m() - inset_m) -
                      inset_m / w.base_radius_m()) {
  // The normals at the flanks' ends, counter-clockwise: the upper flank's turn from its tip
  // (psi_b - t_tip + pi/2) to its foot, the lower flank's mirror from its foot to its tip.
  const double upper_tip = base_half_angle_ - roll_tip_ + 0.5 * kPi;
  const double upper_foot = base_half_angle_ - roll_form_ + 0.5 * kPi;
  normal_range_[0] = {Polar(1.0, upper_tip), Polar(1.0, upper_foot)};
  normal_range_[1] = {Polar(1.0, -upper_foot), Polar(1.0, -upper_tip)};
  cos_tip_half_angle_ = std::cos(tip_half_angle_);
  for (double side : {1.0, -1.0}) {
    corners_.push_back(Polar(tip_radius_, side * tip_half_angle_));
    const auto form = Flank(roll_form_, side);
    corners_.push_back(form);
    const double root = w.root_radius_m();
    if (root < FormRadius(w)) {
      const double angle = std::atan2(form[1], form[0]);
      corners_.push_back(Polar(root, angle));
    }
  }
}

// The flank on the side of positive angles (side +1) or its mirror image (side -1) at roll t:
// r_b (e(psi_b - t) + t e_perp(psi_b - t)), whose polar angle is psi_b - inv(atan t).
std::array<double, 2> ToothProfile::Flank(double roll, double side) const {
  const double a = base_half_angle_ - roll;
  const double x = base_radius_ * (std::cos(a) - roll * std::sin(a));
  const double y = base_radius_ * (std::sin(a) + roll * std::cos(a));
  return {x, side * y};
}

std::array<double, 2> ToothProfile::Support(double dx, double dy) const {
  std::array<double, 2> best = corners_.front();
  double reach = best[0] * dx + best[1] * dy;
  auto consider = [&](const std::array<double, 2>& p) {
    const double r = p[0] * dx + p[1] * dy;
    if (r > reach) reach = r, best = p;
  };
  for (const auto& corner : corners_) consider(corner);
  const double length = std::sqrt(dx * dx + dy * dy);  // GJK's directions are never huge
  if (length == 0.0) return best;
  const double ux = dx / length, uy = dy / length;
  // The upper flank's outward normal at roll t points at psi_b - t + pi/2, so the flank point
  // facing d has t = psi_b + pi/2 - angle(d) and, in Flank, cos(psi_b - t) = u_y and
  // sin(psi_b - t) = -u_x. The lower flank mirrors it. A flank is tried only when d lies between
  // the normals at its two ends (two cross products), so one atan2 at most.
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? 1.0 : -1.0;
    const auto& from = normal_range_[k][0];
    const auto& to = normal_range_[k][1];
    if (from[0] * uy - from[1] * ux < 0.0 || ux * to[1] - uy * to[0] < 0.0) continue;
    double roll = base_half_angle_ + 0.5 * kPi - side * std::atan2(uy, ux);
    roll -= 2.0 * kPi * std::round(roll / (2.0 * kPi));
    if (roll < roll_form_ || roll > roll_tip_) continue;
    const double c = side * uy, s = -ux;  // cos and sin of psi_b - t for this side
    consider({base_radius_ * (c - roll * s), side * base_radius_ * (s + roll * c)});
  }
  if (ux >= cos_tip_half_angle_) consider({tip_radius_ * ux, tip_radius_ * uy});
  return best;
}

double InvoluteWheel::ToothAngle(int k) const {
  const double shift = tooth_position_m.empty() ? 0.0 : tooth_position_m[k] / reference_radius_m();
  return k * angular_pitch_rad() + shift;
}

std::array<double, 2> InvoluteWheel::RingCentre() const {
  return {eccentricity_m() * std::cos(runout_phase_rad),
          eccentricity_m() * std::sin(runout_phase_rad)};
}

std::vector<std::array<double, 2>> WheelOutline(const InvoluteWheel& w, int flank_samples) {
  const auto tooth = ToothOutline(w, flank_samples);
  const auto ring = w.RingCentre();
  std::vector<std::array<double, 2>> outline;
  outline.reserve(w.teeth * (tooth.size() + 1));
  for (int k = 0; k < w.teeth; ++k) {
    // The root land from the middle of the space before the tooth, each tooth where it was made.
    const double centre = w.ToothAngle(k), c = std::cos(centre), s = std::sin(centre);
    const double previous = k == 0 ? w.ToothAngle(w.teeth - 1) - 2.0 * kPi : w.ToothAngle(k - 1);
    const double before = w.tooth_position_m.empty() ? centre - 0.5 * w.angular_pitch_rad()
                                                     : 0.5 * (centre + previous);
    const auto root = Polar(w.root_radius_m(), before);
    outline.push_back({ring[0] + root[0], ring[1] + root[1]});
    for (const auto& p : tooth) {
      outline.push_back({ring[0] + c * p[0] - s * p[1], ring[1] + s * p[0] + c * p[1]});
    }
  }
  return outline;
}

MeshGeometry MeshOf(const InvoluteWheel& a, const InvoluteWheel& b, double centre_distance_error_m,
                    const std::string& name) {
  // "name.key: what", the key as the scenario file names it ("" for the mesh as a whole).
  auto fail = [&](const std::string& key, const std::string& what) {
    throw std::invalid_argument(fmt::format("{}{}{}: {}", name, key.empty() ? "" : ".", key, what));
  };
  if (std::abs(a.module_m - b.module_m) > 1e-12 * a.module_m) {
    fail("", fmt::format("the wheels must have the same module to mesh, got {:g} and {:g} mm",
                         MToMm(a.module_m), MToMm(b.module_m)));
  }
  if (std::abs(a.pressure_angle_rad - b.pressure_angle_rad) > 1e-12) {
    fail("",
         fmt::format("the wheels must have the same pressure angle to mesh, got {:g} and {:g} deg",
                     RadToDeg(a.pressure_angle_rad), RadToDeg(b.pressure_angle_rad)));
  }
  MeshGeometry g = Operating(a, b, centre_distance_error_m);
  const double base_sum = a.base_radius_m() + b.base_radius_m();
  if (!(g.centre_distance_m > base_sum)) {
    fail("centre_distance_error_m",
         fmt::format("the centre distance must exceed the sum of the base "
                     "radii ({:.6g} mm), got {:.6g} mm",
                     MToMm(base_sum), MToMm(g.centre_distance_m)));
  }
  const double aw = g.centre_distance_m;
  const double alpha_w = g.operating_pressure_angle_rad;
  const std::array<const InvoluteWheel*, 2> wheel = {&a, &b};
  const char* side[2] = {"driver", "driven"};
  for (int i = 0; i < 2; ++i) {
    const InvoluteWheel& self = *wheel[i];
    const InvoluteWheel& other = *wheel[1 - i];
    if (aw - other.tip_radius_m() < self.root_radius_m()) {
      fail("centre_distance_error_m",
           fmt::format("the {} wheel's tips would touch the {} wheel's root (centre "
                       "distance {:.6g} mm < {:.6g} mm)",
                       side[1 - i], side[i], MToMm(aw),
                       MToMm(other.tip_radius_m() + self.root_radius_m())));
    }
    // The other wheel's tip must meet this wheel's flank on its involute: the contact nearest
    // this wheel's centre lies a sin(alpha_w) - (other's tip roll) from its base tangent point.
    const double roll = aw * std::sin(alpha_w) - TipRoll(other);
    const double radius = roll >= 0.0 ? std::hypot(self.base_radius_m(), roll) : 0.0;
    if (roll < 0.0 || radius < FormRadius(self) * (1.0 - 1e-12)) {
      fail(
          "",
          fmt::format(
              "the {} wheel's tips would reach below the {} wheel's involute flank (interference); "
              "use more teeth, a positive profile shift or a shorter addendum",
              side[1 - i], side[i]));
    }
  }
  const double base_pitch = kPi * a.module_m * std::cos(a.pressure_angle_rad);
  g.contact_ratio = (TipRoll(a) + TipRoll(b) - aw * std::sin(alpha_w)) / base_pitch;
  g.base_pitch_m = base_pitch;
  for (int i = 0; i < 2; ++i) {
    g.addendum_contact_ratio[i] =
        (TipRoll(*wheel[i]) - wheel[i]->base_radius_m() * std::tan(alpha_w)) / base_pitch;
  }
  if (!(g.contact_ratio >= 1.0)) {
    fail("centre_distance_error_m",
         fmt::format("the contact ratio would be {:.4g}: below 1 the teeth lose contact between "
                     "pairs; reduce the centre distance error",
                     g.contact_ratio));
  }
  if (g.circumferential_backlash_m < -1e-15) {
    fail("centre_distance_error_m",
         fmt::format("the teeth would jam (backlash {:.4g} um); the centre distance "
                     "must not be below {:.6g} mm for this thinning",
                     1e6 * g.circumferential_backlash_m, MToMm(g.nominal_centre_distance_m)));
  }
  g.circumferential_backlash_m = std::max(0.0, g.circumferential_backlash_m);
  g.normal_backlash_m = g.circumferential_backlash_m * std::cos(alpha_w);
  g.play_at_driven_rad = g.circumferential_backlash_m / g.operating_radius_m[1];
  return g;
}

double ThinningForPlay(const InvoluteWheel& driver, const InvoluteWheel& driven,
                       double centre_distance_error_m, double play_rad, bool thin_the_driver) {
  // s_w = 2 r_w (s / (2 r) + ...) is linear in the thinning with slope -r_w / r: the backlash
  // grows by thinning r_w / r. Measure the mesh with the chosen wheel unthinned.
  InvoluteWheel a = driver, b = driven;
  InvoluteWheel& thinned = thin_the_driver ? a : b;
  thinned.thinning_m = 0.0;
  const MeshGeometry g = Operating(a, b, centre_distance_error_m);
  const double r_w = g.operating_radius_m[thin_the_driver ? 0 : 1];
  return (play_rad * g.operating_radius_m[1] - g.circumferential_backlash_m) *
         thinned.reference_radius_m() / r_w;
}

}  // namespace gearsim
