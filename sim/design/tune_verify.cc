#include "sim/design/tune_verify.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "sim/core/units.h"
#include "sim/scenario/plant_descriptor.h"
#include "sim/scenario/scenario_loader.h"

namespace gearsim::sim {
namespace {

constexpr double kToneVolts = 0.6;  // the maglev exam's largest input sine
// A sensor sine small enough that no controller here drives the coil into its limits with it
// (the exam's cascade turns 0.01 mm at 1.5 kHz into about 6.7 V).
constexpr double kNoiseLevel_mm = 0.001;
constexpr double kToneCycles = 10.0;  // whole periods in the late window
constexpr double kKick_deg_s = 20.0;  // the backlash study's kick

std::string BaseText(const ScenarioConfig& base) {
  YAML::Emitter out;
  out << *base.resolved_tree;
  return std::string(out.c_str()) + "\n";
}

const TuneTarget* Target(const LoopEvaluation& e, const std::string& name) {
  for (const TuneTarget& t : e.targets) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

// A tone run: the tone alone (no step) from t = 0, run until both loops' slowest modes have
// decayed (7 time constants of the larger spectral radius, T / -ln rho, at most 20 s), then for
// the late window of at least 10 periods.
std::vector<std::string> ToneOverrides(const ScenarioConfig& base, const TuneOutcome& outcome,
                                       const std::string& tone, double frequency_Hz,
                                       const std::string& spec, double limit) {
  const double period = base.time.control_period_s;
  const double window = std::max(base.metrics.late_window_s, kToneCycles / frequency_Hz);
  const double rho =
      std::max(outcome.scene.spectral_radius, outcome.best.evaluation.spectral_radius);
  const double decay = std::min(20.0, 7.0 * period / -std::log(std::min(rho, 1.0 - 1e-12)));
  // Whole control periods, as the loader demands.
  const double duration = std::ceil((decay + window) / period) * period;
  return {tone, fmt::format("reference.amplitude_{}=0", UnitsOf(base.plant).edge),
          fmt::format("simulation.duration_s={:.10g}", duration),
          fmt::format("metrics.late_window_s={:.10g}", window),
          fmt::format("metrics.specs={{{}: {}}}", spec, limit)};
}

VerifyPair RunPair(const ScenarioConfig& base, const std::string& tuned_yaml,
                   const std::string& tuned_label, std::string variant,
                   std::vector<std::string> overrides) {
  VerifyPair pair{std::move(variant), std::move(overrides), {}, {}, {}, {}};
  const ScenarioConfig scene = LoadScenarioText(BaseText(base), base.source_file, pair.overrides);
  const ScenarioConfig tuned = LoadScenarioText(tuned_yaml, tuned_label, pair.overrides);
  pair.scene = RunScenario(scene);
  pair.tuned = RunScenario(tuned);
  return pair;
}

LimitCycle Hunting(const ScenarioConfig& config, const RunResult& r) {
  const double window_start = config.time.duration_s - config.metrics.late_window_s;
  return DetectLimitCycle(r.recorder.times(), r.recorder.Column("y_deg"), window_start,
                          kRestAmplitude_deg);
}

}  // namespace

Verification VerifyTuned(const ScenarioConfig& base, const std::string& tuned_yaml,
                         const std::string& tuned_label, const TuneOutcome& outcome,
                         double play_deg) {
  Verification v;
  v.pairs.push_back(RunPair(base, tuned_yaml, tuned_label, "step", {}));
  const Specs& specs = base.metrics.specs;
  const PlantDescriptor& plant = DescriptorOf(base);
  if (specs.disturbance_below_Hz && specs.disturbance_attenuation) {
    if (const TuneTarget* t = Target(outcome.best.evaluation, "disturbance_attenuation");
        t && t->at_Hz) {
      const models::Disturbance& d = plant.InputDisturbance(base);
      const double volts =
          d.kind == models::Disturbance::Kind::kSine ? std::abs(d.volts) : kToneVolts;
      const std::string tone =
          fmt::format("disturbance={{type: sine, volts: {}, frequency_Hz: {:.6g}, start_s: 0}}",
                      volts, *t->at_Hz);
      v.pairs.push_back(
          RunPair(base, tuned_yaml, tuned_label,
                  fmt::format("input sine {} V at {:.4g} Hz (the band's worst)", volts, *t->at_Hz),
                  ToneOverrides(base, outcome, tone, *t->at_Hz, "disturbance_attenuation",
                                *specs.disturbance_attenuation)));
    }
  }
  if (specs.noise_above_Hz && specs.noise_attenuation) {
    const TuneTarget* t = Target(outcome.best.evaluation, "noise_attenuation");
    // A run measures a tone with at least 4 samples per period of its record.
    const double highest = 0.25 / base.time.control_period_s;
    if (!DescriptorOf(base).takes_sensor_tones()) {
      v.not_verified.push_back(
          "noise_attenuation: the servo's sensor has no sine noise for a run to inject");
    } else if (t && t->at_Hz) {
      const double f = std::min(*t->at_Hz, highest);
      const std::string tone = fmt::format(
          "plant.sensor={{noise: sine, level_mm: {}, frequency_Hz: {:.6g}}}", kNoiseLevel_mm, f);
      v.pairs.push_back(RunPair(
          base, tuned_yaml, tuned_label,
          fmt::format("sensor sine {} mm at {:.4g} Hz ({})", kNoiseLevel_mm, f,
                      f < *t->at_Hz ? "the highest a run's record resolves" : "the band's worst"),
          ToneOverrides(base, outcome, tone, f, "noise_attenuation", *specs.noise_attenuation)));
    }
  }
  if (specs.hunting_pp_deg) {
    const double step = base.reference.step_time_s();
    const double window_start =
        base.time.duration_s - HuntingWindow_s(base.metrics, base.time.duration_s, step);
    const double kick_time = KickBeforeWindow_s(window_start, step);
    VerifyPair pair =
        RunPair(base, tuned_yaml, tuned_label,
                fmt::format("the step kicked: {} deg/s on the load at {:.4g} s (the hunting spec)",
                            kKick_deg_s, kick_time),
                {fmt::format("plant.load_kick={{time_s: {:.10g}, speed_deg_s: {}}}", kick_time,
                             kKick_deg_s),
                 fmt::format("metrics.specs={{hunting_pp_deg: {}}}", *specs.hunting_pp_deg)});
    pair.kicked = true;
    v.pairs.push_back(std::move(pair));
  }
  const models::GearTrainParams* train = DescriptorOf(base).GearTrain(base);
  if (train && play_deg > 0.0 && train->mesh(models::Mesh::kMotorLoad).backlash_rad == 0.0) {
    VerifyPair pair = RunPair(
        base, tuned_yaml, tuned_label, fmt::format("step with {} deg of motor-load play", play_deg),
        {fmt::format("plant.meshes.motor_load.backlash_deg={}", play_deg),
         fmt::format("metrics.late_window_s={:.10g}",
                     0.5 * (base.time.duration_s - base.reference.step_time_s()))});
    const ScenarioConfig played =
        LoadScenarioText(BaseText(base), base.source_file, pair.overrides);
    pair.scene_cycle = Hunting(played, pair.scene);
    pair.tuned_cycle = Hunting(played, pair.tuned);
    v.pairs.push_back(std::move(pair));
  }
  for (const VerifyPair& p : v.pairs) {
    // The play variant is a comparison, not a spec of the scene.
    if (!p.scene_cycle) v.tuned_passed = v.tuned_passed && p.tuned.metrics.passed;
  }
  return v;
}

std::string VerificationReport(const ScenarioConfig& base, const TuneOutcome& outcome,
                               const Verification& v) {
  const LoopUnits units = UnitsOf(base.plant);
  std::string t = "\nverify: Bullet runs of the scene's controller and the tuned one\n";
  for (const VerifyPair& p : v.pairs) {
    t += fmt::format("{}\n", p.variant);
    for (const std::string& o : p.overrides) t += fmt::format("  --set {}\n", o);
    t += fmt::format("  {:<26} {:>12} {:>12}   limit\n", "", "scene's", "tuned");
    const auto& a = p.scene.metrics.checks;
    const auto& b = p.tuned.metrics.checks;
    auto value = [](double x) { return std::isfinite(x) ? fmt::format("{:.4g}", x) : "never"; };
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
      t += fmt::format("  {:<26} {:>12} {:>12}   <= {:<10.4g} {}\n", a[i].name, value(a[i].value),
                       value(b[i].value), b[i].limit,
                       p.scene_cycle ? "" : (b[i].passed ? "PASS" : "FAIL"));
    }
    const Metrics& ma = p.scene.metrics;
    const Metrics& mb = p.tuned.metrics;
    t += fmt::format("  {:<26} {:>12.4g} {:>12.4g}\n", "control_energy_V2_s",
                     ma.control_energy_V2_s, mb.control_energy_V2_s);
    t += fmt::format("  {:<26} {:>12.4g} {:>12.4g}\n", "saturation_time_s", ma.saturation_time_s,
                     mb.saturation_time_s);
    t += fmt::format("  {:<26} {:>12.4g} {:>12.4g}\n", "peak_current_A", ma.peak_current_A,
                     mb.peak_current_A);
    t += fmt::format("  {:<26} {:>12.4g} {:>12.4g}\n", fmt::format("iae_{}_s", units.si), ma.iae,
                     mb.iae);
    if (p.kicked) {
      const TuneTarget* scene = Target(outcome.scene, "hunting_pp_deg");
      const TuneTarget* tuned = Target(outcome.best.evaluation, "hunting_pp_deg");
      if (scene && tuned) {
        t += fmt::format("  {:<26} {:>12.4g} {:>12.4g}   (the exact map's, as tuned)\n",
                         "hunting_pp_deg (map)", scene->value, tuned->value);
      }
      auto verdict = [](const Metrics& m) { return m.hunting ? m.hunting->verdict : "-"; };
      t += fmt::format("  {:<26} {:>12} {:>12}\n", "hunting (run's window)",
                       verdict(p.scene.metrics), verdict(p.tuned.metrics));
    }
    if (p.scene_cycle && p.tuned_cycle) {
      auto cycle = [](const LimitCycle& c) {
        return c.found ? fmt::format("{:.3g} deg, {:.3g} s", c.peak_to_peak, c.period_s)
                       : c.verdict;
      };
      t += fmt::format("  {:<26} {:>12} {:>12}   (peak to peak, period; late window)\n", "hunting",
                       cycle(*p.scene_cycle), cycle(*p.tuned_cycle));
    }
  }
  for (const std::string& n : v.not_verified) t += fmt::format("not verified  {}\n", n);
  t += fmt::format(
      "verdict: the tuned controller {} every spec in the Bullet runs of the scene as it is\n",
      v.tuned_passed ? "meets" : "does NOT meet");
  // The play run is a comparison, not a spec of the scene: said apart from the verdict, so that
  // a tuned loop that hunts with play is not read as passing there.
  for (const VerifyPair& p : v.pairs) {
    if (!p.scene_cycle || !p.tuned_cycle) continue;
    auto ending = [](const RunResult& run, const LimitCycle& c) {
      const std::optional<double>& ts = run.metrics.settling_time_s;
      std::string s = ts ? fmt::format("settles at {:.4g} s", *ts) : std::string("never settles");
      if (c.found) {
        s += fmt::format(", hunting {:.3g} deg peak to peak every {:.3g} s", c.peak_to_peak,
                         c.period_s);
      }
      return s;
    };
    t += fmt::format("{} (a comparison, not a spec): the scene's controller {}; the tuned one {}\n",
                     p.variant, ending(p.scene, *p.scene_cycle), ending(p.tuned, *p.tuned_cycle));
  }
  return t;
}

}  // namespace gearsim::sim
