// What a tuning holds a loop to: each target's value on the loop as it runs (the sampled step's
// metrics, the bands' worst gains, the distance from -1) and its excess over its limit.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/analysis/hunting_cycles.h"
#include "sim/analysis/hunting_map.h"
#include "sim/analysis/loop_response.h"
#include "sim/analysis/sampled_run.h"
#include "sim/design/tuner.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const char* const kDistance = "distance_from_-1";
const char* const kEnergy = "control_energy_V2_s";
const char* const kHunting = "hunting_pp_deg";

// Which attenuation specs the loop can judge: over a band, or at the scene's tone.
struct Judgeable {
  bool disturbance = false, noise = false, hunting = false;
  std::vector<std::string> not_tuned;
};

Judgeable WhatCanBeJudged(const ScenarioConfig& config) {
  Judgeable j;
  const Specs& specs = config.metrics.specs;
  const PlantDescriptor& plant = DescriptorOf(config);
  const models::Disturbance& d = plant.InputDisturbance(config);
  if (specs.disturbance_attenuation) {
    j.disturbance = specs.disturbance_below_Hz ||
                    (d.kind == models::Disturbance::Kind::kSine && d.volts != 0.0);
    if (!j.disturbance) {
      j.not_tuned.push_back(
          "disturbance_attenuation: no band (metrics.specs.disturbance_below_Hz) and no sine "
          "input disturbance to judge it at");
    }
  }
  if (specs.hunting_pp_deg) {
    const std::string why = HuntingMapUnavailable(config);
    j.hunting = why.empty();
    if (!j.hunting) j.not_tuned.push_back("hunting_pp_deg: " + why);
  }
  if (specs.noise_attenuation) {
    j.noise = specs.noise_above_Hz || plant.SensorToneOf(config).has_value();
    if (!j.noise) {
      j.not_tuned.push_back(
          "noise_attenuation: no band (metrics.specs.noise_above_Hz) and no sine sensor noise to "
          "judge it at");
    }
  }
  return j;
}

// ln(value / limit) with the floors that keep a perfect value (no overshoot) finite, and an
// unreached time (never settled) worse than any reached one.
double Excess(const TuneTarget& t, double available_s) {
  if (t.lower_limit) return std::log(t.limit / std::max(t.value, 1e-6 * t.limit));
  if (!t.judged) return std::log(std::max(t.value, 1e-30));
  double v = t.value;
  if (!std::isfinite(v)) v = std::max(1.5 * available_s, 1.5 * t.limit) * std::exp(1.0);
  // No overshoot or no hunting is perfect, and as good as a thousandth of the limit.
  const double floor = t.name == "overshoot_pct" || t.name == kHunting ? 1e-3 : 1e-6;
  return std::log(std::max(v, floor * t.limit) / t.limit);
}

// Each target's value on a stable loop: the sampled step's metrics, the bands' worst gains, the
// distance from -1.
void ValueTargets(const ScenarioConfig& config, const ScenarioLoop& loop, LoopEvaluation& e) {
  const Specs& specs = config.metrics.specs;
  const PlantDescriptor& plant = DescriptorOf(config);
  const double nyquist = kPi / config.time.control_period_s;
  const auto& dist = plant.InputDisturbance(config);
  const std::optional<SensorTone> tone = plant.SensorToneOf(config);
  for (TuneTarget& t : e.targets) {
    FrequencyPeak peak;
    if (t.name == "settling_time_s") {
      t.value = e.metrics.settling_time_s.value_or(kInf);
    } else if (t.name == "overshoot_pct") {
      t.value = e.metrics.overshoot_pct;
    } else if (t.name == "rise_time_s") {
      t.value = e.metrics.rise_time_s.value_or(kInf);
    } else if (t.name == "steady_state_error") {
      t.value = std::abs(e.metrics.steady_state_error);
    } else if (t.name == "disturbance_attenuation") {
      const Eigen::VectorXd input = loop.sampled_closed_loop.g.col(1);
      peak = specs.disturbance_below_Hz
                 ? LargestSampledGain(loop, input, plant.lowest_frequency_rad_s(),
                                      2.0 * kPi * *specs.disturbance_below_Hz)
                 : FrequencyPeak{SampledGain(loop, input, 2.0 * kPi * dist.frequency_Hz),
                                 2.0 * kPi * dist.frequency_Hz};
      t.value = peak.value;
      t.at_Hz = peak.w_rad_s / (2.0 * kPi);
    } else if (t.name == "noise_attenuation") {
      const Eigen::VectorXd& input = loop.noise_input.value();
      peak = specs.noise_above_Hz
                 ? LargestSampledGain(loop, input, 2.0 * kPi * *specs.noise_above_Hz, nyquist)
                 : FrequencyPeak{SampledGain(loop, input, 2.0 * kPi * tone->frequency_Hz),
                                 2.0 * kPi * tone->frequency_Hz};
      t.value = peak.value;
      t.at_Hz = peak.w_rad_s / (2.0 * kPi);
    } else if (t.name == kHunting) {
      t.value = HuntingSwing_deg(config, TunerHuntingSearch(config));
    } else if (t.name == kEnergy) {
      t.value = e.metrics.control_energy_V2_s;
    } else {
      peak = ModulusMargin(loop, plant.lowest_frequency_rad_s());
      t.value = peak.value;
      t.at_Hz = peak.w_rad_s / (2.0 * kPi);
    }
  }
}

}  // namespace

HuntingSearch TunerHuntingSearch(const ScenarioConfig& config) {
  HuntingSearch s;
  s.steps_rad = {config.reference.step_size()};
  s.kicks_rad_s = {DegToRad(20.0), -DegToRad(20.0)};
  s.settle_s = 2.0;
  s.observe_s = 1.0;
  return s;
}

LoopEvaluation EvaluateLoop(const ScenarioConfig& config, const TuneRequest& request) {
  LoopEvaluation e;
  const Specs& specs = config.metrics.specs;
  const Judgeable judgeable = WhatCanBeJudged(config);
  const double available = config.time.duration_s - config.reference.step_time_s();
  auto add = [&](const char* name, const std::optional<double>& limit) {
    if (limit) e.targets.push_back({name, kInf, *limit, false, std::nullopt});
  };
  add("settling_time_s", specs.settling_time_s);
  add("overshoot_pct", specs.overshoot_pct);
  add("rise_time_s", specs.rise_time_s);
  add("steady_state_error", specs.steady_state_error);
  if (judgeable.disturbance) add("disturbance_attenuation", specs.disturbance_attenuation);
  if (judgeable.noise) add("noise_attenuation", specs.noise_attenuation);
  if (judgeable.hunting) add(kHunting, specs.hunting_pp_deg);
  e.targets.push_back({kDistance, 0.0, request.min_distance, true, std::nullopt});
  e.targets.push_back({kEnergy, kInf, 1.0, false, std::nullopt, false});

  try {
    const ScenarioLoop loop = LoopOf(config);
    const Eigen::MatrixXd& f = loop.sampled_closed_loop.f;
    e.spectral_radius = f.eigenvalues().cwiseAbs().maxCoeff();
    e.stable = e.spectral_radius < 1.0;
    if (e.stable) {
      const SampledRun run = RunSampledLoop(config);
      e.stable = std::all_of(run.output.begin(), run.output.end(),
                             [](double y) { return std::isfinite(y); });
      if (e.stable) e.metrics = SampledRunMetrics(config, run);
    }
    if (e.stable) ValueTargets(config, loop, e);
  } catch (const std::exception&) {
    e.stable = false;  // a controller the loop cannot realize counts as the worst there is
  }
  for (const TuneTarget& t : e.targets) {
    // An unstable loop: every target far off, and further the further out its poles are.
    e.excess.push_back(e.stable ? Excess(t, available)
                                : 10.0 + 100.0 * std::max(e.spectral_radius - 1.0, 0.0));
  }
  if (!e.stable) {
    for (TuneTarget& t : e.targets) t.value = t.lower_limit ? 0.0 : kInf;
  }
  return e;
}

std::vector<std::string> SpecsTheLoopCannotJudge(const ScenarioConfig& config) {
  return WhatCanBeJudged(config).not_tuned;
}

}  // namespace gearsim::sim
