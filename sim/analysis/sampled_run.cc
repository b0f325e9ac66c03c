#include "sim/analysis/sampled_run.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "sim/run/simulator.h"
#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

// Keeps the controller's unsaturated output from its Record.
class CommandTap final : public SignalSink {
 public:
  void Add(std::string_view name, double value) override {
    if (name == "controller.u_V") command = value;
  }
  double command = 0.0;
};

}  // namespace

SampledRun RunSampledLoop(const ScenarioConfig& config) {
  const ControllerDescriptor& kind = DescriptorOf(config.controller);
  if (kind.StateFeedback(config.controller)) {
    throw std::invalid_argument(
        "the sampled loop runs a PID, a transfer function or a cascade, not state feedback");
  }
  const PlantDescriptor& plant = DescriptorOf(config);
  const double period = config.time.control_period_s;
  const controllers::StateSpace held = controllers::Discretize(
      plant.LoopModel(config), period, {controllers::Discretization::kZoh, 0.0});
  const models::Disturbance& disturbance = plant.InputDisturbance(config);
  const std::unique_ptr<controllers::Controller> controller = MakeController(config);

  SampledRun run;
  const CommandRange limits = kind.Limits(config.controller);
  run.command_min = limits.min;
  run.command_max = limits.max;
  const long steps = std::lround(config.time.duration_s / period);
  for (auto* v : {&run.time_s, &run.reference, &run.output, &run.command}) v->reserve(steps + 1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(held.order());
  CommandTap tap;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * period;
    const double y = (held.c * x)(0, 0);
    const double r = config.reference.At(t);
    double u = 0.0;
    controller->Update(t, period, {&r, 1}, {&y, 1}, {&u, 1});
    controller->Record(tap);
    run.time_s.push_back(t);
    run.reference.push_back(r);
    run.output.push_back(y);
    run.command.push_back(tap.command);
    const double applied = std::clamp(u, run.command_min, run.command_max) + disturbance.At(t);
    x = held.a * x + held.b * applied;
  }
  return run;
}

Metrics SampledRunMetrics(const ScenarioConfig& config, const SampledRun& run) {
  const std::vector<double> no_current(run.time_s.size(), 0.0);
  StepResponse response;
  response.time_s = run.time_s;
  response.output = run.output;
  response.command_V = run.command;
  response.current_A = no_current;
  response.step_time_s = config.reference.step_time_s();
  response.final_reference = config.reference.At(response.step_time_s);
  response.initial = response.final_reference - config.reference.step_size();
  response.command_min = run.command_min;
  response.command_max = run.command_max;
  return ComputeMetrics(response, config.metrics);
}

}  // namespace gearsim::sim
