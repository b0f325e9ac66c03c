#pragma once
// `gearsim design tune --verify`: the tuned scene and the scene's own controller run side by side
// in the nonlinear Bullet simulation, each spec judged by the run's own judge.

#include <optional>
#include <string>
#include <vector>

#include "sim/design/tuner.h"
#include "sim/run/limit_cycle.h"
#include "sim/run/run_scenario.h"

namespace gearsim::sim {

/// One pair of runs, the scene's controller and the tuned one, of the same variant:
///  - "step": the scenes as they are, every spec a run can judge;
///  - per attenuation spec tuned over its band, a tone at the band's worst frequency (the
///    tuner's) without the step: an input sine of the scene's amplitude (0.6 V without one: the
///    maglev exam's largest) from t = 0, or a sensor sine of 0.001 mm, the run long enough for
///    both loops' slowest modes to decay and then 10 periods in the late window, judged on that
///    spec alone;
///  - servo scenes: the step with `play_deg` of motor-load play (unless the scene has play), its
///    hunting measured over the second half of the time after the step (DetectLimitCycle);
///  - with a hunting spec: the step kicked as the backlash study kicks it (20 deg/s on the load,
///    landing before the hunting window), judged on that spec alone.
struct VerifyPair {
  std::string variant;
  std::vector<std::string> overrides;  // what the variant sets on both scenes
  RunResult scene, tuned;
  std::optional<LimitCycle> scene_cycle, tuned_cycle;  // the play variant, in deg
  bool kicked = false;  // the hunting spec's kicked step: the map's values beside the runs'
};

struct Verification {
  std::vector<VerifyPair> pairs;
  bool tuned_passed = true;               // every check of the tuned scene's runs passed
  std::vector<std::string> not_verified;  // an attenuation no run can inject, and why
};

/// `tuned_yaml`: the tuned scene's text (TunedScene), named `tuned_label` in messages.
Verification VerifyTuned(const ScenarioConfig& base, const std::string& tuned_yaml,
                         const std::string& tuned_label, const TuneOutcome& outcome,
                         double play_deg);

/// The side-by-side table: per run variant each check (scene's, tuned, limit, PASS/FAIL) and the
/// metrics a user compares (control energy, time in saturation, peak current, IAE; hunting).
std::string VerificationReport(const ScenarioConfig& base, const TuneOutcome& outcome,
                               const Verification& v);

}  // namespace gearsim::sim
