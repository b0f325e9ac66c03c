#include "sim/run/metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "sim/core/errors.h"
#include "sim/core/units.h"

namespace gearsim::sim {
namespace {

void Judge(std::vector<SpecCheck>& checks, const std::string& name, std::optional<double> value,
           std::optional<double> limit) {
  if (!limit) return;
  checks.push_back({name, value.value_or(INFINITY), *limit, value.has_value() && *value <= *limit});
}

}  // namespace

StepMetrics MeasureStep(std::span<const double> time_s, std::span<const double> output,
                        double step_time_s, double initial, double final_reference, double band) {
  GEARSIM_DEMAND(time_s.size() == output.size() && time_s.size() >= 2);
  StepMetrics m;
  const double step = final_reference - initial;
  const double sign = step >= 0.0 ? 1.0 : -1.0;
  const double magnitude = std::abs(step);
  std::optional<double> t10, t90;
  double peak = -INFINITY;
  double last_outside = step_time_s;
  bool ever_outside = false;
  for (std::size_t k = 0; k < time_s.size(); ++k) {
    const double t = time_s[k];
    if (t < step_time_s) continue;
    // Progress along the step: 0 at the initial level, 1 at the reference.
    const double progress = magnitude > 0.0 ? sign * (output[k] - initial) / magnitude : 1.0;
    if (!t10 && progress >= 0.1) t10 = t;
    if (!t90 && progress >= 0.9) t90 = t;
    peak = std::max(peak, progress);
    if (std::abs(final_reference - output[k]) > band) {
      last_outside = t;
      ever_outside = true;
    }
  }
  // A regulation run (no step) has no rise time.
  if (t10 && t90 && magnitude > 0.0) m.rise_time_s = *t90 - *t10;
  // Still outside at the last sample means it never settled within the run.
  if (!ever_outside) {
    m.settling_time_s = 0.0;
  } else if (last_outside < time_s.back()) {
    m.settling_time_s = last_outside - step_time_s;
  }
  m.overshoot_pct = magnitude > 0.0 ? std::max(0.0, (peak - 1.0) * 100.0) : 0.0;
  return m;
}

double SettlingBand(const MetricsConfig& config, double step_size) {
  return config.settling_band.value_or(std::abs(step_size) *
                                       config.settling_band_pct.value_or(1.0) / 100.0);
}

double Resolution(const MetricsConfig& config, double step_size, double band,
                  double sensor_quantum) {
  const double scale = step_size != 0.0 ? std::abs(step_size) : band;
  return std::max(config.resolution_of_step * scale, sensor_quantum);
}

void ZeroBelowResolution(double resolution, double step_size, double& overshoot_pct,
                         double& steady_state_error) {
  // Below the resolution a difference is round-off (a peak 4e-16 past the reference) or an
  // integrator's last 1e-12, not a property of the loop.
  if (overshoot_pct / 100.0 * std::abs(step_size) < resolution) overshoot_pct = 0.0;
  if (std::abs(steady_state_error) < resolution) steady_state_error = 0.0;
}

Metrics ComputeMetrics(const StepResponse& s, const MetricsConfig& config) {
  GEARSIM_DEMAND(s.time_s.size() == s.output.size() && s.time_s.size() >= 2);
  Metrics m;
  const std::size_t n = s.time_s.size();
  const double dt = s.time_s[1] - s.time_s[0];
  m.settling_band = SettlingBand(config, s.final_reference - s.initial);
  const StepMetrics step =
      MeasureStep(s.time_s, s.output, s.step_time_s, s.initial, s.final_reference, m.settling_band);
  m.rise_time_s = step.rise_time_s;
  m.settling_time_s = step.settling_time_s;
  m.overshoot_pct = step.overshoot_pct;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = s.time_s[k];
    m.peak_current_A = std::max(m.peak_current_A, std::abs(s.current_A[k]));
    if (t < s.step_time_s) continue;
    const double error = s.final_reference - s.output[k];
    m.iae += std::abs(error) * dt;
    m.ise += error * error * dt;
    m.itae += (t - s.step_time_s) * std::abs(error) * dt;
    m.control_energy_V2_s += s.command_V[k] * s.command_V[k] * dt;
    if (s.command_V[k] > s.command_max || s.command_V[k] < s.command_min) m.saturation_time_s += dt;
  }
  const double end_time = s.time_s[n - 1];
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (s.time_s[k] >= end_time - config.steady_state_window_s + 0.5 * dt) {
      sum += s.output[k];
      ++count;
    }
  }
  m.steady_state_error = s.final_reference - sum / std::max(count, 1);
  const double step_size = s.final_reference - s.initial;
  m.resolution = Resolution(config, step_size, m.settling_band, s.sensor_quantum);
  if (config.record_raw_values) {
    m.raw_overshoot_pct = m.overshoot_pct;
    m.raw_steady_state_error = m.steady_state_error;
  }
  ZeroBelowResolution(m.resolution, step_size, m.overshoot_pct, m.steady_state_error);
  return m;
}

std::vector<SpecCheck> JudgeSpecs(const SpecInputs& in, const Specs& specs, LoopUnits units) {
  std::vector<SpecCheck> checks;
  Judge(checks, "settling_time_s", in.step.settling_time_s, specs.settling_time_s);
  Judge(checks, "overshoot_pct", in.step.overshoot_pct, specs.overshoot_pct);
  Judge(checks, "rise_time_s", in.step.rise_time_s, specs.rise_time_s);
  if (specs.steady_state_error) {
    Judge(checks, std::string("steady_state_error_") + units.edge,
          units.edge_per_si * std::abs(in.steady_state_error),
          units.edge_per_si * *specs.steady_state_error);
  }
  // Judged only where the tone was injected (or modelled); elsewhere nobody can tell.
  if (in.disturbance_attenuation) {
    Judge(checks, "disturbance_attenuation", in.disturbance_attenuation,
          specs.disturbance_attenuation);
  }
  if (in.noise_attenuation) {
    Judge(checks, "noise_attenuation", in.noise_attenuation, specs.noise_attenuation);
  }
  if (in.hunting_pp_deg) Judge(checks, "hunting_pp_deg", in.hunting_pp_deg, specs.hunting_pp_deg);
  return checks;
}

std::string SpecCheckLine(const SpecCheck& c, const std::string& verdict) {
  const std::string value = std::isfinite(c.value) ? fmt::format("{:.4g}", c.value) : kNever;
  return fmt::format("spec {:<24} {:>10} <= {:<8g} {}", c.name, value, c.limit, verdict);
}

bool AllPassed(const std::vector<SpecCheck>& checks) {
  return std::all_of(checks.begin(), checks.end(), [](const SpecCheck& c) { return c.passed; });
}

void JudgeMetrics(Metrics& m, const Specs& specs, LoopUnits units) {
  // A window too short to tell fails the spec, as a time never reached does.
  std::optional<double> hunting;
  if (m.hunting) {
    hunting = m.hunting->verdict == kWindowTooShort ? INFINITY : m.hunting->peak_to_peak;
  }
  m.checks = JudgeSpecs({{m.rise_time_s, m.settling_time_s, m.overshoot_pct},
                         m.steady_state_error,
                         m.disturbance_attenuation,
                         m.noise_attenuation,
                         hunting},
                        specs, units);
  m.passed = AllPassed(m.checks);
}

std::optional<double> ToneAmplitude(std::span<const double> time_s, std::span<const double> signal,
                                    double frequency_Hz, double window_s) {
  const std::size_t n = time_s.size();
  if (n < 2 || frequency_Hz <= 0.0) return std::nullopt;
  const double dt = time_s[1] - time_s[0];
  const double period = 1.0 / frequency_Hz;
  if (period < 4.0 * dt) return std::nullopt;
  const double periods = std::floor(std::min(window_s, time_s[n - 1] - time_s[0]) / period);
  if (periods < 1.0) return std::nullopt;
  // Whole periods in samples, as close as the sampling allows.
  const std::size_t count = static_cast<std::size_t>(std::lround(periods * period / dt));
  if (count < 4 || count > n) return std::nullopt;
  const std::size_t first = n - count;
  double mean = 0.0;
  for (std::size_t k = first; k < n; ++k) mean += signal[k];
  mean /= static_cast<double>(count);
  double in_phase = 0.0, quadrature = 0.0;
  for (std::size_t k = first; k < n; ++k) {
    const double phase = 2.0 * kPi * frequency_Hz * time_s[k];
    in_phase += (signal[k] - mean) * std::cos(phase);
    quadrature += (signal[k] - mean) * std::sin(phase);
  }
  return 2.0 * std::hypot(in_phase, quadrature) / static_cast<double>(count);
}

}  // namespace gearsim::sim
