#include "sim/analysis/linear_specs.h"

#include <Eigen/Dense>
#include <cmath>

#include "sim/core/units.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {

PredictedStep PredictScenesStep(const ScenarioConfig& config, const ScenarioLoop& loop) {
  const double step = config.reference.step_size();
  return PredictStep(loop, step, SettlingBand(config.metrics, step),
                     config.time.duration_s - config.reference.step_time_s());
}

LinearSpecVerdict JudgeSpecsOnLinearModel(const ScenarioConfig& config, const ScenarioLoop& loop,
                                          const PredictedStep& step) {
  LinearSpecVerdict v;
  const Specs& specs = config.metrics.specs;
  const double final_reference = config.reference.At(config.reference.step_time_s());

  v.values.step = step.step;

  const controllers::SampledLoop& s = loop.sampled_closed_loop;
  const long n = s.f.rows();
  const Eigen::MatrixXd rest = Eigen::MatrixXd::Identity(n, n) - s.f;
  const PlantDescriptor& plant = DescriptorOf(config);
  const models::Disturbance& d = plant.InputDisturbance(config);
  // The disturbance as the end of the run sees it, where the steady state is measured.
  const bool constant_on =
      d.kind == models::Disturbance::Kind::kConstant && d.start_s <= config.time.duration_s;
  const double constant_volts = constant_on ? d.volts : 0.0;
  const Eigen::VectorXd drive = s.g.col(0) * final_reference + s.g.col(1) * constant_volts;
  v.values.steady_state_error = final_reference - (s.h * rest.fullPivLu().solve(drive))(0, 0);
  const double step_size = config.reference.step_size();
  ZeroBelowResolution(Resolution(config.metrics, step_size, SettlingBand(config.metrics, step_size),
                                 plant.SensorQuantum(config)),
                      step_size, v.values.step.overshoot_pct, v.values.steady_state_error);

  const double nyquist_rad_s = kPi / config.time.control_period_s;
  if (specs.disturbance_below_Hz) {
    const FrequencyPeak worst = LargestSampledGain(loop, s.g.col(1), plant.lowest_frequency_rad_s(),
                                                   2.0 * kPi * *specs.disturbance_below_Hz);
    v.values.disturbance_attenuation = worst.value;
    v.disturbance_worst =
        LinearSpecVerdict::BandWorst{*specs.disturbance_below_Hz, worst.w_rad_s / (2.0 * kPi)};
  } else if (d.kind == models::Disturbance::Kind::kSine && d.volts != 0.0) {
    v.values.disturbance_attenuation = SampledGain(loop, s.g.col(1), 2.0 * kPi * d.frequency_Hz);
  } else if (specs.disturbance_attenuation) {
    v.not_judged.push_back(
        "disturbance_attenuation: the scene injects no sine input disturbance (set "
        "disturbance={type: sine, volts: V, frequency_Hz: F} to judge it at F, or "
        "metrics.specs.disturbance_below_Hz for a band)");
  }
  const std::optional<SensorTone> noise = plant.SensorToneOf(config);
  const bool noise_tone = noise.has_value();
  if (specs.noise_above_Hz && loop.noise_input) {
    const FrequencyPeak worst = LargestSampledGain(
        loop, *loop.noise_input, 2.0 * kPi * *specs.noise_above_Hz, nyquist_rad_s);
    v.values.noise_attenuation = worst.value;
    v.noise_worst =
        LinearSpecVerdict::BandWorst{*specs.noise_above_Hz, worst.w_rad_s / (2.0 * kPi)};
  } else if (noise_tone && loop.noise_input) {
    v.values.noise_attenuation =
        SampledGain(loop, *loop.noise_input, 2.0 * kPi * noise->frequency_Hz);
  } else if (specs.noise_attenuation) {
    v.not_judged.push_back(noise_tone ? "noise_attenuation: the loop model of state feedback "
                                        "does not carry its estimator's noise path"
                                      : "noise_attenuation: the scene injects no sine sensor "
                                        "noise (set plant.sensor={noise: sine, level_mm: L, "
                                        "frequency_Hz: F} to judge it at F, or "
                                        "metrics.specs.noise_above_Hz for a band)");
  }
  v.checks = JudgeSpecs(v.values, specs, UnitsOf(config.plant));
  v.passed = AllPassed(v.checks);
  return v;
}

}  // namespace gearsim::sim
