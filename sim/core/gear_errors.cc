#include "sim/core/gear_errors.h"

#include <fmt/format.h>

#include <algorithm>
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

  // The rings' centre distance and the tilt of the line through them, with the driver turned by
  // beta and the driven wheel by theta.
  std::pair<double, double> Rings(double beta, double theta) const {
    const double dx = a_m + driven.eccentricity_m() * std::cos(phi_2 + theta) -
                      driver.eccentricity_m() * std::cos(phi_1 + beta);
    const double dy = driven.eccentricity_m() * std::sin(phi_2 + theta) -
                      driver.eccentricity_m() * std::sin(phi_1 + beta);
    return {std::hypot(dx, dy), std::atan2(dy, dx)};
  }

  double PlayAt(double centre_distance_m) const {
    return MeshOf(driver, driven, error_m + centre_distance_m - a_m, name).play_at_driven_rad;
  }

  // The driver's turn at the stop on `side` with the driven wheel held at theta: perfect wheels
  // on the rings' line (tilted by tau) stop at beta - tau = -ratio (theta - tau) +- ratio play / 2,
  // where the rings' distance and tilt depend on beta itself (a fixed point, e << a).
  double StopAt(double theta, double side) const {
    double beta = -ratio * theta;
    for (int i = 0; i < 50; ++i) {
      const auto [distance, tau] = Rings(beta, theta);
      const double next = -ratio * (theta - tau) + tau + side * 0.5 * ratio * PlayAt(distance);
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
                           name};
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
