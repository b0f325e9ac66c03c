#include "sim/loop_response.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "controllers/state_feedback.h"
#include "sim/loop_model.h"
#include "sim/run.h"

namespace gearsim::sim {
namespace {

using controllers::StateSpace;
using controllers::TransferFunction;

StateSpace Continuous(const TransferFunction& tf) { return controllers::Realize(tf); }

StateSpace PidContinuous(const controllers::PidParams& p) {
  // kp + ki / s + kd s / (1 + tau s)
  const double tau = p.derivative_filter_s;
  const controllers::Polynomial num =
      controllers::Add(controllers::Add(controllers::Multiply({p.kp, 0.0}, {tau, 1.0}),
                                        controllers::Multiply({p.ki}, {tau, 1.0})),
                       {p.kd, 0.0, 0.0});
  return Continuous({num, controllers::Multiply({1.0, 0.0}, {tau, 1.0})});
}

// 1 + H: the same model with D + 1.
StateSpace PlusOne(StateSpace s) {
  s.d(0, 0) += 1.0;
  return s;
}

// The controller from e = -y (r = 0) to u, continuous and as discretized.
void Controllers(const ScenarioConfig& config, StateSpace& continuous, StateSpace& sampled) {
  const ControllerConfig& c = config.controller;
  const double t = config.time.control_period_s;
  switch (c.kind) {
    case ControllerConfig::Kind::kPid:
      continuous = PidContinuous(c.pid);
      sampled = controllers::DiscretePidModel(c.pid, t);
      return;
    case ControllerConfig::Kind::kTransferFunction:
      continuous = Continuous(c.transfer_function);
      sampled = controllers::Discretize(continuous, t, c.discretization);
      return;
    case ControllerConfig::Kind::kCascade: {
      // v = C1 (C2 (r - y) - y) = -C1 (1 + C2) y for r = 0; each block discretized on its own.
      const StateSpace inner = Continuous(c.inner), outer = Continuous(c.outer);
      continuous = controllers::Series(PlusOne(outer), inner);
      sampled = controllers::Series(PlusOne(controllers::Discretize(outer, t, c.discretization)),
                                    controllers::Discretize(inner, t, c.discretization));
      return;
    }
    case ControllerConfig::Kind::kStateFeedback:
      return;
  }
}

// Negative unit feedback around the sampled plant (D = 0) and controller.
Eigen::MatrixXd ClosedLoop(const StateSpace& plant, const StateSpace& controller) {
  const int n = plant.order(), m = controller.order();
  Eigen::MatrixXd f(n + m, n + m);
  f.topLeftCorner(n, n) = plant.a - plant.b * controller.d * plant.c;
  f.topRightCorner(n, m) = plant.b * controller.c;
  f.bottomLeftCorner(m, n) = -controller.b * plant.c;
  f.bottomRightCorner(m, m) = controller.a;
  return f;
}

}  // namespace

ScenarioLoop LoopOf(const ScenarioConfig& config) {
  ScenarioLoop loop;
  loop.period_s = config.time.control_period_s;
  loop.plant = config.plant == PlantKind::kServo ? ServoLoopModel(config.servo)
                                                 : MaglevLoopModel(config.maglev);
  const StateSpace held =
      controllers::Discretize(loop.plant, loop.period_s, {controllers::Discretization::kZoh, 0.0});
  if (config.controller.kind == ControllerConfig::Kind::kStateFeedback) {
    const controllers::StateFeedbackParams& sf = config.controller.state_feedback;
    loop.open_loop = controllers::LoopAtPlantInput(sf, loop.plant);
    loop.sampled_closed_loop = controllers::SampledClosedLoop(sf, loop.plant, loop.period_s).f;
    return loop;
  }
  StateSpace continuous, sampled;
  Controllers(config, continuous, sampled);
  loop.open_loop = controllers::Series(continuous, loop.plant);
  loop.sampled_open_loop = controllers::Series(sampled, held);
  loop.sampled_closed_loop = ClosedLoop(held, sampled);
  return loop;
}

std::complex<double> ContinuousAt(const StateSpace& model, double w_rad_s) {
  return controllers::DiscreteAt(model, {0.0, w_rad_s});
}

std::complex<double> SampledAt(const StateSpace& model, double w_rad_s, double period_s) {
  return controllers::DiscreteAt(model, std::polar(1.0, w_rad_s * period_s));
}

void WriteBode(const std::filesystem::path& path, const ScenarioLoop& loop, double w_min_rad_s,
               int points) {
  const double w_max = std::numbers::pi / loop.period_s;
  std::string csv =
      "frequency_rad_s,frequency_Hz,plant_dB,plant_deg,loop_dB,loop_deg,sampled_loop_dB,"
      "sampled_loop_deg\n";
  // Phases unwrapped along frequency, starting in (-360, 0].
  double previous[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < points; ++i) {
    const double w = w_min_rad_s * std::pow(w_max / w_min_rad_s, i / (points - 1.0)) *
                     (i == points - 1 ? 1.0 - 1e-9 : 1.0);
    const std::complex<double> values[3] = {
        ContinuousAt(loop.plant, w), ContinuousAt(loop.open_loop, w),
        loop.sampled_open_loop ? SampledAt(*loop.sampled_open_loop, w, loop.period_s)
                               : std::complex<double>(NAN, NAN)};
    csv += fmt::format("{},{}", w, w / (2.0 * std::numbers::pi));
    for (int k = 0; k < 3; ++k) {
      double phase = std::arg(values[k]) * 180.0 / std::numbers::pi;
      if (i == 0) {
        if (phase > 0.0) phase -= 360.0;
      } else if (std::isfinite(phase)) {
        phase += 360.0 * std::round((previous[k] - phase) / 360.0);
      }
      previous[k] = phase;
      csv += fmt::format(",{},{}", 20.0 * std::log10(std::abs(values[k])), phase);
    }
    csv += "\n";
  }
  WriteFileAtomically(path, csv);
}

}  // namespace gearsim::sim
