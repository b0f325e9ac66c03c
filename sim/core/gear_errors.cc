#include "sim/core/gear_errors.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "sim/core/units.h"

namespace gearsim {

double Iso1328Rounded(double value_um) {
  if (value_um < 5.0) return std::round(value_um * 10.0) / 10.0;
  if (value_um <= 10.0) return std::round(value_um * 2.0) / 2.0;
  return std::round(value_um);
}

Iso1328Tolerances Iso1328(int grade, double module_m, double reference_diameter_m) {
  if (grade < 1 || grade > 11) {
    throw std::invalid_argument(fmt::format(
        "accuracy_grade: ISO 1328-1:2013 has flank tolerance classes 1 to 11, got {}", grade));
  }
  const double m = MToMm(module_m), d = MToMm(reference_diameter_m);
  const double step = std::pow(std::sqrt(2.0), grade - 5);
  Iso1328Tolerances t;
  t.grade = grade;
  t.single_pitch_m = MmToM(1e-3 * Iso1328Rounded((0.001 * d + 0.4 * m + 5.0) * step));
  const double cumulative_um = (0.002 * d + 0.55 * std::sqrt(d) + 0.7 * m + 12.0) * step;
  t.cumulative_pitch_m = MmToM(1e-3 * Iso1328Rounded(cumulative_um));
  t.runout_m = MmToM(1e-3 * Iso1328Rounded(0.9 * cumulative_um));
  return t;
}

std::vector<double> PitchPattern(int teeth, double limit_m, std::uint64_t seed) {
  if (!(limit_m > 0.0)) return {};
  std::mt19937_64 rng(seed);
  std::vector<double> f(teeth);
  for (double& v : f) {
    v = limit_m * (2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0);
  }
  double mean = 0.0;
  for (double v : f) mean += v / teeth;
  double largest = 0.0;
  for (double& v : f) {
    v -= mean;
    largest = std::max(largest, std::abs(v));
  }
  if (largest > limit_m) {
    for (double& v : f) v *= limit_m / largest;
  }
  std::vector<double> position(teeth, 0.0);
  for (int k = 1; k < teeth; ++k) position[k] = position[k - 1] + f[k - 1];
  return position;
}

std::vector<double> SinglePitchDeviations(const std::vector<double>& position_m) {
  const std::size_t n = position_m.size();
  std::vector<double> f(n);
  for (std::size_t k = 0; k < n; ++k) f[k] = position_m[(k + 1) % n] - position_m[k];
  return f;
}

namespace {

// One mesh with eccentric rings: the driver's centre at the origin, the driven wheel's at (a, 0),
// each ring off its centre by its eccentricity at world angle phi + the wheel's turn.
struct EccentricMesh {
  const InvoluteWheel& driver;
  const InvoluteWheel& driven;
  double error_m, a_m, ratio, phi_1, phi_2;
  const std::string& name;
  double tooth_phase_1 = 0.0, tooth_phase_2 = 0.0;  // where tooth 0 of each points at zero turn

  // The rings' centre distance and the tilt of the line through them, with the driver turned by
  // beta and the driven wheel by theta.
  std::pair<double, double> Rings(double beta, double theta) const {
    const double dx = a_m + driven.eccentricity_m() * std::cos(phi_2 + theta) -
                      driver.eccentricity_m() * std::cos(phi_1 + beta);
    const double dy = driven.eccentricity_m() * std::sin(phi_2 + theta) -
                      driver.eccentricity_m() * std::sin(phi_1 + beta);
    return {std::hypot(dx, dy), std::atan2(dy, dx)};
  }

  // The perfect wheels' geometry at the rings' distance.
  MeshGeometry At(double centre_distance_m) const {
    return MeshOf(driver, driven, error_m + centre_distance_m - a_m, name);
  }

  std::array<double, 4> RingCentres(double beta, double theta) const {  // x_1, y_1, x_2, y_2
    return {driver.eccentricity_m() * std::cos(phi_1 + beta),
            driver.eccentricity_m() * std::sin(phi_1 + beta),
            a_m + driven.eccentricity_m() * std::cos(phi_2 + theta),
            driven.eccentricity_m() * std::sin(phi_2 + theta)};
  }

  // Wheels with pitch deviations: where the driver turning towards `side` from beta first
  // touches, given where perfect wheels would (`perfect`). Tooth i moved by position_i along its
  // reference circle is its wheel turned by position_i / r, so a pair of driver tooth i and driven
  // tooth j whose contact on the line of action lies on the path of contact (from the driven
  // wheel's tip, eps_2 base pitches before the pitch point, to the driver's, eps_1 after; a flank
  // at eta from the line of centres on the operating pitch circle touches r_b1 eta along it, in
  // the direction the driver turns) stops at perfect - u_ij, u_ij = (position_1,i + position_2,j)
  // / r_1. A pair off the path can still touch first at a tip: the driven tooth's tip corner on
  // the driver's flank, or the driver's tip corner on the driven tooth's flank, each found on the
  // involutes themselves. The first touch of all the pairs near the line of centres is the stop.
  // `g` is the perfect wheels' geometry at the rings' distance, tilted by tau.
  double FirstTouch(double beta, double theta, double side, double perfect, double tau,
                    const MeshGeometry& g) const {
    if (driver.tooth_position_m.empty() && driven.tooth_position_m.empty()) return perfect;
    const std::array<double, 4> c = RingCentres(beta, theta);
    const double r_1 = driver.reference_radius_m(), r_b1 = driver.base_radius_m();
    const double half_1 = driver.HalfThicknessAngle(g.operating_radius_m[0]);
    const double pitch_1 = driver.angular_pitch_rad(), pitch_2 = driven.angular_pitch_rad();
    const double from = -g.addendum_contact_ratio[1] * g.base_pitch_m;
    const double to = g.addendum_contact_ratio[0] * g.base_pitch_m;
    const double tip_1 = driver.tip_radius_m(), tip_2 = driven.tip_radius_m();
    const double form_1 = std::max(driver.root_radius_m(), driver.base_radius_m());
    const double form_2 = std::max(driven.root_radius_m(), driven.base_radius_m());
    auto near = [&](double angle) {
      return angle + 2.0 * kPi * std::round((perfect - angle) / (2.0 * kPi));
    };
    // The driver's turn that puts its tooth i's flank on the world point (x, y) at radius R.
    auto through = [&](int i, double x, double y, double radius) {
      return near(std::atan2(y - c[1], x - c[0]) - side * driver.HalfThicknessAngle(radius) -
                  tooth_phase_1 - driver.ToothAngle(i));
    };
    double stop = perfect;
    bool found = false;
    auto take = [&](double candidate) {
      if (!found || side * (candidate - stop) < 0.0) stop = candidate;
      found = true;
    };
    for (int i = 0; i < driver.teeth; ++i) {
      // Tooth i's centreline from the line of centres, in (-pi, pi].
      const double gamma =
          std::remainder(tooth_phase_1 + beta + driver.ToothAngle(i) - tau, 2.0 * kPi);
      if (std::abs(gamma) > 2.5 * pitch_1) continue;
      // Its partner: the driven tooth half a pitch ahead of it towards `side`, where the rolling
      // pitch circles map the driver's angle x to the driven wheel's -x r_w1 / r_w2 about the
      // driven wheel's line of centres (towards the driver, tau + pi).
      const double partner = -(gamma + side * 0.5 * pitch_1) / ratio;
      const double tooth_0 = tooth_phase_2 + theta - tau - kPi;
      const int j = static_cast<int>(
          ((std::lround((partner - tooth_0) / pitch_2) % driven.teeth) + driven.teeth) %
          driven.teeth);
      const double along = side * r_b1 * (gamma + side * half_1);
      if (along >= from && along <= to) {
        take(perfect - (Position(driver, i) + Position(driven, j)) / r_1);
      }
      // The flank of driven tooth j facing the driver's (its side `side` too) at radius R.
      const double centre_2 = tooth_phase_2 + theta + driven.ToothAngle(j);
      auto flank_2 = [&](double radius) {
        const double angle = centre_2 + side * driven.HalfThicknessAngle(radius);
        return std::array<double, 2>{c[2] + radius * std::cos(angle),
                                     c[3] + radius * std::sin(angle)};
      };
      // The driven tooth's tip corner on the driver's flank.
      const std::array<double, 2> corner = flank_2(tip_2);
      const double at = std::hypot(corner[0] - c[0], corner[1] - c[1]);
      if (at >= form_1 && at <= tip_1) take(through(i, corner[0], corner[1], at));
      // The driver's tip corner on the driven tooth's flank: where the driver's tip circle
      // crosses it (the flank runs from the driven wheel's form circle inwards to its tip).
      auto reach = [&](double radius) {
        const std::array<double, 2> p = flank_2(radius);
        return std::hypot(p[0] - c[0], p[1] - c[1]) - tip_1;
      };
      double lo = form_2, hi = tip_2;
      const double at_lo = reach(lo);
      if (at_lo * reach(hi) > 0.0) continue;
      for (int k = 0; k < 48; ++k) {  // to 2^-48 of the flank's height: below 1e-17 m
        const double mid = 0.5 * (lo + hi);
        (reach(mid) * at_lo > 0.0 ? lo : hi) = mid;
      }
      const std::array<double, 2> touch = flank_2(0.5 * (lo + hi));
      take(through(i, touch[0], touch[1], tip_1));
    }
    return stop;
  }

  static double Position(const InvoluteWheel& wheel, int k) {
    return wheel.tooth_position_m.empty() ? 0.0 : wheel.tooth_position_m[k];
  }

  // The driver's turn at the stop on `side` with the driven wheel held at theta: perfect wheels
  // on the rings' line (tilted by tau) stop at beta - tau = -ratio (theta - tau) +- ratio play / 2,
  // where the rings' distance and tilt depend on beta itself (a fixed point, e << a), less the
  // pitch deviations' shift.
  double StopAt(double theta, double side) const {
    double beta = -ratio * theta;
    for (int i = 0; i < 50; ++i) {
      const auto [distance, tau] = Rings(beta, theta);
      const MeshGeometry g = At(distance);
      const double perfect =
          -ratio * (theta - tau) + tau + side * 0.5 * ratio * g.play_at_driven_rad;
      const double next = FirstTouch(beta, theta, side, perfect, tau, g);
      if (std::abs(next - beta) <= 1e-16 * std::max(1.0, std::abs(beta))) return next;
      beta = next;
    }
    return beta;
  }
};

}  // namespace

std::vector<PlayAtAngle> PlayAtDrivenAngles(const InvoluteWheel& driver,
                                            const InvoluteWheel& driven,
                                            double centre_distance_error_m, double driver_phase_rad,
                                            double driven_phase_rad,
                                            const std::vector<double>& driven_angles_rad,
                                            const std::string& name) {
  const double a = MeshOf(driver, driven, centre_distance_error_m, name).centre_distance_m;
  const EccentricMesh mesh{driver,
                           driven,
                           centre_distance_error_m,
                           a,
                           static_cast<double>(driven.teeth) / driver.teeth,
                           driver_phase_rad + driver.runout_phase_rad,
                           driven_phase_rad + driven.runout_phase_rad,
                           name,
                           driver_phase_rad,
                           driven_phase_rad};
  std::vector<PlayAtAngle> plays;
  for (const double theta : driven_angles_rad) {
    PlayAtAngle p;
    p.driven_angle_rad = theta;
    p.centre_distance_change_m = mesh.Rings(-mesh.ratio * theta, theta).first - a;
    try {
      p.play_rad = (mesh.StopAt(theta, 1.0) - mesh.StopAt(theta, -1.0)) / mesh.ratio;
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument(fmt::format(
          "{}: the teeth jam {:.4g} deg into the driven wheel's revolution, where the wheels' "
          "runout brings them {:.3g} um closer; reduce the runout or give more play",
          name, RadToDeg(theta), -1e6 * p.centre_distance_change_m));
    }
    plays.push_back(p);
  }
  return plays;
}

std::vector<PlayAtAngle> PlayAlongRevolution(const InvoluteWheel& driver,
                                             const InvoluteWheel& driven,
                                             double centre_distance_error_m,
                                             double driver_phase_rad, double driven_phase_rad,
                                             int samples, const std::string& name) {
  std::vector<double> angles;
  for (int i = 0; i < samples; ++i) angles.push_back(2.0 * kPi * i / samples);
  return PlayAtDrivenAngles(driver, driven, centre_distance_error_m, driver_phase_rad,
                            driven_phase_rad, angles, name);
}

}  // namespace gearsim
