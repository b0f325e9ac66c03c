#pragma once
// The scene's own specs (metrics.specs) judged on its linear model, by the same judge as a run
// (JudgeSpecs), so `analyze` and `run` of one scene never hold two different sets of limits.

#include <optional>
#include <string>
#include <vector>

#include "sim/analysis/loop_response.h"
#include "sim/run/metrics.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// What the linear model says of each spec, measured as a run would measure it, on the loop as
/// it runs (sampled at the control period, no saturation):
///  - rise, settling and overshoot: the predicted response to the scene's step (MeasureStep, the
///    scene's settling band), over the time the run has after its step;
///  - steady-state error: r - y_ss at the sampled loop's equilibrium under the scene's final
///    reference and its constant input disturbance (0 V for none or a sine);
///  - disturbance attenuation: the largest |y / d| below metrics.specs.disturbance_below_Hz, or
///    without that band |y / d| at the frequency of the scene's sine input disturbance;
///  - noise attenuation: the largest |y / n| from metrics.specs.noise_above_Hz to the Nyquist
///    frequency, or without that band |y / n| at the frequency of the scene's sine sensor noise.
/// An attenuation spec is judged only over its band or when the scene injects that tone, as in a
/// run (the reason is in not_judged otherwise), and noise not for state feedback, whose estimator
/// the loop model does not carry.
struct LinearSpecVerdict {
  SpecInputs values;
  std::vector<SpecCheck> checks;
  bool passed = true;
  std::vector<std::string> not_judged;  // "noise_attenuation: the scene injects no sine noise"
  /// An attenuation judged over a band: the band's edge and where its largest gain is (Hz).
  struct BandWorst {
    double edge_Hz = 0.0, at_Hz = 0.0;
  };
  std::optional<BandWorst> disturbance_worst, noise_worst;
};

/// `step`: PredictStep of the scene's step with its band, over the time the run has after it.
LinearSpecVerdict JudgeSpecsOnLinearModel(const ScenarioConfig& config, const ScenarioLoop& loop,
                                          const PredictedStep& step);

/// The scene's step as `loop` answers it: PredictStep with the scene's step, band and duration.
PredictedStep PredictScenesStep(const ScenarioConfig& config, const ScenarioLoop& loop);

}  // namespace gearsim::sim
