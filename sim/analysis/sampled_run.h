#pragma once
// The scene's loop as it runs, without Bullet: its own controller (the simulator's code, with its
// discretization, saturation and anti-windup) at the control period against the plant's exact
// zero-order-hold model, the command clamped to the amplifier's range and the scene's input
// disturbance added after it. Cheap enough to be called thousands of times by the tuner.

#include <vector>

#include "sim/run/metrics.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// One sample per control period, t_k = k T for k = 0 .. duration / T:
///   y_k = C x_k,  u_k = controller(t_k, r(t_k), y_k),
///   x_{k+1} = A_d x_k + B_d (clamp(u_k, u_min, u_max) + d(t_k)),  x_0 = 0,
/// with (A_d, B_d) the ZOH model of the plant's linear model (x, u in V deviations, y in the loop
/// unit) and d held over the period (exact for no or a constant disturbance, which is all a step
/// response sees; a sine's value at t_k stands for its period). No sensor noise, no quantization.
struct SampledRun {
  std::vector<double> time_s, reference, output;
  std::vector<double> command;  // the controller's unsaturated output (controller.u_V)
  double command_min = 0.0, command_max = 0.0;
};

/// @pre the controller is a PID, a transfer function or a cascade (state feedback needs the
/// plant's true state, which the linear model's coordinates do not carry): throws
/// std::invalid_argument otherwise.
SampledRun RunSampledLoop(const ScenarioConfig& config);

/// The run's metrics of that response (ComputeMetrics; no current is modelled, so the peak
/// current is 0), not judged.
Metrics SampledRunMetrics(const ScenarioConfig& config, const SampledRun& run);

}  // namespace gearsim::sim
