#include "sim/analysis/backlash_prediction.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "controllers/describing_function.h"
#include "controllers/pid.h"
#include "controllers/state_feedback.h"
#include "sim/analysis/cut_open_servo.h"
#include "sim/analysis/rest_play.h"
#include "sim/core/units.h"
#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

using Complex = std::complex<double>;
using controllers::StateSpace;

Eigen::Matrix2cd ResponseAt(const StateSpace& s, double w) {
  const long n = s.a.rows();
  const Eigen::MatrixXcd m =
      Complex(0.0, w) * Eigen::MatrixXcd::Identity(n, n) - s.a.cast<Complex>();
  return s.c.cast<Complex>() * m.partialPivLu().solve(s.b.cast<Complex>()) + s.d.cast<Complex>();
}

Complex DiscreteResponse(const StateSpace& s, double w, double period_s) {
  const long n = s.a.rows();
  const Complex z = std::exp(Complex(0.0, w * period_s));
  const Eigen::MatrixXcd m = z * Eigen::MatrixXcd::Identity(n, n) - s.a.cast<Complex>();
  return (s.c.cast<Complex>() * m.partialPivLu().solve(s.b.cast<Complex>()))(0, 0) + s.d(0, 0);
}

}  // namespace

BacklashPrediction PredictBacklashCycle(const ScenarioConfig& config) {
  BacklashPrediction p;
  if (!DescriptorOf(config).has_gear_train()) {
    p.note = "the prediction is for the servo's gear play";
    return p;
  }
  const models::GearTrainParams& train = config.servo().train;
  if (train.gearhead.backlash_rad > 0.0 || train.load_sensor.backlash_rad > 0.0) {
    p.note = "the prediction covers play in the motor-load mesh only";
    return p;
  }
  const RestPlay rest = RestPlayOf(config);
  const double play = rest.play_rad;
  if (!(play > 0.0)) {
    p.available = true;
    p.note = "no play: no backlash limit cycle";
    return p;
  }
  const double period = config.time.control_period_s;
  // The controller from the measured load angle to the command, as it runs.
  const std::optional<StateSpace> at_rest =
      DescriptorOf(config.controller).AtRest(config.controller, period);
  if (!at_rest) {
    p.note = "the prediction covers PID and measured-output state-feedback controllers";
    return p;
  }
  const StateSpace& controller = *at_rest;
  const StateSpace plant = CutOpenServo(config.servo());
  auto loop = [&](double w) {
    const Eigen::Matrix2cd g = ResponseAt(plant, w);
    const Complex hold = std::abs(w * period) < 1e-9 ? Complex(1.0)
                                                     : (1.0 - std::exp(Complex(0.0, -w * period))) /
                                                           Complex(0.0, w * period);
    const Complex d = DiscreteResponse(controller, w, period) * hold;
    const Complex closed = 1.0 - g(0, 0) * d;
    return std::pair{g(1, 1) + g(1, 0) * d * g(0, 1) / closed, g(0, 1) / closed};
  };
  // The teeth law is rigid too: exact involutes in contact are a dead zone of their computed
  // play (docs/model.md 4a), so the DF is the rigid contact's, not a spring of stiffness 0.
  const bool rigid = train.motor_load.law != models::ContactLaw::kElastic;
  // The rigid law as a spring far stiffer than anything the loop reaches below Nyquist.
  const double stiffness = rigid ? 1e10 : train.motor_load.stiffness_Nm_per_rad;
  const double half = 0.5 * play;
  const double nyquist = kPi / period;
  // The contact's spring and damper both act only outside the gap: N = (k + j w d) F(A), F the
  // unit dead zone's DF, so the balance is 1 = F(A) (k + j w d) L_x(j w).
  const double damping = rigid ? 0.0 : train.motor_load.damping_Nm_s_per_rad;
  const auto solutions = controllers::SolveHarmonicBalance(
      [&](double w) { return Complex(stiffness, w * damping) * loop(w).first; },
      [&](double a) { return controllers::DeadZoneDf(a, half, 1.0); }, 0.5, nyquist, half,
      1e9 * half);
  p.available = true;
  p.note = fmt::format(
      "dead zone of half-width b/2 between the two inertias ({}), harmonic balance on the "
      "sampled-data loop (controller at T = {} s, ZOH fundamental), w in [0.5, pi/T]{}",
      rigid ? "rigid contact, k -> oo"
            : fmt::format("k = {} N m/rad, d = {} N m s/rad", stiffness, damping),
      period, RestPlayText(rest));
  for (const auto& s : solutions) {
    PredictedCycle cycle;
    cycle.frequency_Hz = s.frequency_rad_s / (2.0 * kPi);
    cycle.gap_amplitude_rad = s.amplitude;
    const double w = s.frequency_rad_s;
    cycle.output_amplitude_rad =
        std::abs(loop(w).second * Complex(stiffness, w * damping)) * s.n * s.amplitude;
    cycle.stable = s.stable;
    p.cycles.push_back(cycle);
  }
  return p;
}

nlohmann::json ToJson(const BacklashPrediction& p) {
  nlohmann::json j = {{"available", p.available}, {"formulation", p.note}};
  j["cycles"] = nlohmann::json::array();
  for (const PredictedCycle& c : p.cycles) {
    j["cycles"].push_back({{"frequency_Hz", c.frequency_Hz},
                           {"output_amplitude_deg", RadToDeg(c.output_amplitude_rad)},
                           {"gap_amplitude_deg", RadToDeg(c.gap_amplitude_rad)},
                           {"stable", c.stable}});
  }
  return j;
}

}  // namespace gearsim::sim
