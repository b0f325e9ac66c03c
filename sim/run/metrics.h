#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// The recorded signals the metrics are computed from, sampled at the control steps.
struct StepResponse {
  std::span<const double> time_s;
  std::span<const double> output;
  std::span<const double> command_V;  // unsaturated controller output
  std::span<const double> current_A;
  double step_time_s = 0.0;
  double initial = 0.0;  // reference before the step
  double final_reference = 0.0;
  double command_min = 0.0;  // the controller's output limits: beyond them is saturation
  double command_max = 0.0;
  LoopUnits units{"rad", "deg", 180.0 / 3.141592653589793};  // for naming and scaling specs
};

struct SpecCheck {
  std::string name;
  double value = 0.0;
  double limit = 0.0;
  bool passed = false;
};

/// Step metrics, all measured from the step time. Rise time 10-90 % of the step (first
/// crossings), settling: the last time the output is outside the band (0 if never), measured
/// from the step; overshoot: peak past the final reference, in % of the step; steady-state error:
/// reference minus the mean output over the final window; IAE, ISE, ITAE of e = r - y in rad
/// (rectangle rule at the control period); saturation time: total time |u| > limit.
struct Metrics {
  std::optional<double> rise_time_s;      // empty when the 90 % level is never reached
  std::optional<double> settling_time_s;  // empty when still outside the band at the end
  double settling_band = 0.0;
  double overshoot_pct = 0.0;
  double steady_state_error = 0.0;
  double iae = 0.0;
  double ise = 0.0;
  double itae = 0.0;
  double control_energy_V2_s = 0.0;  // integral of u^2
  double saturation_time_s = 0.0;
  double peak_current_A = 0.0;
  // Tone attenuation, when the scenario injects a sinusoidal input disturbance or sensor noise:
  // the amplitude of the true output at that frequency over the late window (SI units of the
  // loop output) and its ratio to the injected amplitude (per V, or per unit of noise).
  std::optional<double> disturbance_output_amplitude;
  std::optional<double> disturbance_attenuation;
  std::optional<double> noise_output_amplitude;
  std::optional<double> noise_attenuation;
  std::vector<SpecCheck> checks;
  bool passed = true;
};

/// Amplitude of the tone at `frequency_Hz` in `signal`: the single-bin DFT (in-phase and
/// quadrature sums, mean removed) over the largest whole number of periods that fits in the last
/// `window_s`. Empty when not even one period fits or the sampling is too coarse (< 4 per period).
std::optional<double> ToneAmplitude(std::span<const double> time_s, std::span<const double> signal,
                                    double frequency_Hz, double window_s);

/// Adds the pass/fail checks of the attenuation specs (call after filling the amplitudes); a spec
/// whose tone the run did not inject is not judged.
void JudgeAttenuation(Metrics& metrics, const Specs& specs);

Metrics ComputeMetrics(const StepResponse& response, const MetricsConfig& config);

}  // namespace gearsim::sim
