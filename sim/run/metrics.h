#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/run/limit_cycle.h"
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
  double sensor_quantum = 0.0;  // the measurement's step (an ADC's), loop SI unit; 0: none
};

struct SpecCheck {
  std::string name;
  double value = 0.0;  // infinite when the metric was never reached (it never settled)
  double limit = 0.0;
  bool passed = false;
};

/// The step metrics of one response, as the run's record and the linear analysis's predicted step
/// both measure them: rise time 10-90 % of the step (first crossings); settling time the last
/// time the output is outside the band around the final reference (0 if never), measured from
/// the step; overshoot the peak past the final reference, in % of the step.
struct StepMetrics {
  std::optional<double> rise_time_s;      // empty when the 90 % level is never reached
  std::optional<double> settling_time_s;  // empty when still outside the band at the end
  double overshoot_pct = 0.0;
};

/// `output` sampled at `time_s`, a step at step_time_s from `initial` to `final_reference`, judged
/// with a band of half-width `band` (absolute, the output's unit).
/// @pre the spans have the same size, at least 2.
StepMetrics MeasureStep(std::span<const double> time_s, std::span<const double> output,
                        double step_time_s, double initial, double final_reference, double band);

/// The settling band's half-width for a step of `step_size`: the absolute band if the scene gives
/// one, else its percentage (default 1 %) of |step_size|.
double SettlingBand(const MetricsConfig& config, double step_size);

/// What the specs are judged on. An empty step time fails its spec (never reached); an empty
/// attenuation is not judged (the run injected no such tone, or the model cannot tell).
struct SpecInputs {
  StepMetrics step;
  double steady_state_error = 0.0;  // loop SI unit, signed
  std::optional<double> disturbance_attenuation;
  std::optional<double> noise_attenuation;
  std::optional<double> hunting_pp_deg;  // judged when given (a run's late window, or the map)
};

/// Pass/fail of every spec the scene sets, in one fixed order (settling, overshoot, rise,
/// steady-state error in the loop's edge unit, disturbance and noise attenuation, hunting). The one
/// judge of specs: `run` applies it to the record and `analyze` to the linear model.
std::vector<SpecCheck> JudgeSpecs(const SpecInputs& inputs, const Specs& specs, LoopUnits units);

/// How every printed line says that a time was never reached (a run that never settled): one
/// word for the summary, analyze, the study's report and the tuner. Data files keep their empty
/// value (JSON null, an empty CSV cell).
inline constexpr const char* kNever = "never";

/// One check as a line: "spec overshoot_pct  0 <= 5  PASS", with `verdict` ("PASS" or "FAIL",
/// "met" or "NOT met") and kNever for a time never reached.
std::string SpecCheckLine(const SpecCheck& check, const std::string& verdict);

/// True when every check passed (and when there is none).
bool AllPassed(const std::vector<SpecCheck>& checks);

/// A run's metrics, all measured from the step time: the step metrics (see StepMetrics);
/// steady-state error: reference minus the mean output over the final window; IAE, ISE, ITAE of
/// e = r - y in the loop's SI unit (rectangle rule at the control period); saturation time: total
/// time the command is beyond the limits.
struct Metrics {
  std::optional<double> rise_time_s;      // empty when the 90 % level is never reached
  std::optional<double> settling_time_s;  // empty when still outside the band at the end
  double settling_band = 0.0;
  double overshoot_pct = 0.0;
  double steady_state_error = 0.0;
  /// The loop's resolution (loop SI unit): max(resolution_of_step x the step, or the band with
  /// no step; the sensor's quantum). The overshoot and the steady-state error are 0 below it,
  /// their values before that in the raw_ fields when the scene records them.
  double resolution = 0.0;
  std::optional<double> raw_overshoot_pct, raw_steady_state_error;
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
  /// With a hunting spec: the load angle (deg) over the late window, HuntingWindow_s: its peak
  /// to peak is what the spec judges, whatever the verdict (a cycle, at rest, still decaying).
  std::optional<LimitCycle> hunting;
  std::vector<SpecCheck> checks;
  bool passed = true;
};

/// Amplitude of the tone at `frequency_Hz` in `signal`: the single-bin DFT (in-phase and
/// quadrature sums, mean removed) over the largest whole number of periods that fits in the last
/// `window_s`. Empty when not even one period fits or the sampling is too coarse (< 4 per period).
std::optional<double> ToneAmplitude(std::span<const double> time_s, std::span<const double> signal,
                                    double frequency_Hz, double window_s);

/// The loop's resolution (loop SI unit, docs/model.md section 5): resolution_of_step times the
/// step's size (with no step, the settling band's half-width), or the sensor's quantum if larger.
double Resolution(const MetricsConfig& config, double step_size, double band,
                  double sensor_quantum);
/// Sets an overshoot (in % of `step_size`) and a steady-state error (loop SI unit) that are
/// below `resolution` to 0: the one rule for a run's metrics and the linear model's.
void ZeroBelowResolution(double resolution, double step_size, double& overshoot_pct,
                         double& steady_state_error);

/// Every metric of the record except the tones (see ToneAmplitude); `checks` and `passed` are
/// left for JudgeSpecs once the tones are measured.
Metrics ComputeMetrics(const StepResponse& response, const MetricsConfig& config);

/// A run's metrics judged: fills `checks` by JudgeSpecs and `passed`.
void JudgeMetrics(Metrics& metrics, const Specs& specs, LoopUnits units);

}  // namespace gearsim::sim
