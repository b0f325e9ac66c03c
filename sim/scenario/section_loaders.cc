#include "sim/scenario/section_loaders.h"

#include <fmt/format.h>

#include <cmath>

#include "sim/core/units.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

// A level or step of the loop's output, either sign; and a tolerance or band, above 0 (or from
// 0 when `zero_ok`), each within the plant's loop limit.
Bounds LoopLevel(PlantKind plant) {
  const double limit = DescriptorOf(plant).loop_limit();
  return Closed(-limit, limit);
}
Bounds LoopTolerance(PlantKind plant, bool zero_ok) {
  const double limit = DescriptorOf(plant).loop_limit();
  return zero_ok ? Closed(0.0, limit) : AboveUpTo(0.0, limit);
}

// The loop's output quantity in a key: an angle for the servo, a length for the maglev.
std::optional<double> LoopQuantity(YamlMap& map, const std::string& base, PlantKind plant,
                                   const Bounds& edge_bounds) {
  return DescriptorOf(plant).ReadLoopQuantity(map, base, edge_bounds);
}

std::string LoopKey(const std::string& base, PlantKind plant) {
  return base + "_" + UnitsOf(plant).edge;
}

// A missing loop quantity, with a hint when it was given in another plant's unit.
[[noreturn]] void MissingLoopQuantity(const YamlMap& map, const std::string& base, PlantKind plant,
                                      const std::string& what) {
  const PlantDescriptor& own = DescriptorOf(plant);
  const LoopUnits u = own.units();
  std::string problem = fmt::format("missing; expected {} in {} ({}_{} or {}_{})", what, u.edge,
                                    base, u.edge, base, u.si);
  for (const PlantDescriptor* other : AllDescriptors()) {
    if (other == &own) continue;
    for (const std::string unit : {other->units().edge, other->units().si}) {
      if (!map.Has(base + "_" + unit)) continue;
      problem += fmt::format("; {}_{} is {}, for the {}", base, unit, other->loop_quantity(),
                             other->type());
      map.Fail(LoopKey(base, plant), problem);
    }
  }
  map.Fail(LoopKey(base, plant), problem);
}

}  // namespace

TimeConfig ReadTime(YamlMap map, PlantKind plant) {
  TimeConfig time;
  time.duration_s = map.Number("duration_s", time.duration_s, map.Range("duration_s"));
  time.physics_step_s =
      map.Number("physics_step_s", time.physics_step_s, map.Range("physics_step_s"));
  time.control_period_s =
      map.Number("control_period_s", time.control_period_s, map.Range("control_period_s"));
  // Whole multiples: the controller acts every `substeps` physics steps, and the run ends on a
  // control step, so the duration recorded is the duration run.
  auto multiple = [&](const char* key, double value, double unit, const char* unit_key) {
    const double ratio = value / unit;
    const long count = std::lround(ratio);
    if (count < 1 || std::abs(ratio - count) > 1e-9 * ratio) {
      map.Fail(key, fmt::format("must be an integer multiple of {} = {:g}, got {:g}", unit_key,
                                unit, value));
    }
    return count;
  };
  time.substeps = static_cast<int>(
      multiple("control_period_s", time.control_period_s, time.physics_step_s, "physics_step_s"));
  const long periods =
      multiple("duration_s", time.duration_s, time.control_period_s, "control_period_s");
  if (periods < kMinControlPeriods) {
    map.Fail("duration_s",
             fmt::format("must last at least {} control periods ({:g} s), got {:g} s",
                         kMinControlPeriods, kMinControlPeriods * time.control_period_s,
                         time.duration_s));
  }
  time.max_physics_steps =
      map.Number("max_physics_steps", time.max_physics_steps, map.Range("max_physics_steps"));
  const PlantDescriptor& d = DescriptorOf(plant);
  const std::string scheme =
      map.Choice("step_scheme", {"symplectic_euler", "leapfrog"}, d.default_step_scheme());
  if (scheme == "leapfrog" && !d.runs_leapfrog()) {
    map.Fail("step_scheme", fmt::format("leapfrog is the servo's (its motor torque depends on the "
                                        "speed); the {} runs {}",
                                        d.type(), d.default_step_scheme()));
  }
  time.step_scheme =
      scheme == "leapfrog" ? models::StepScheme::kLeapfrog : models::StepScheme::kSymplecticEuler;
  if (d.has_gear_train()) {
    time.merge_rigid_ratios = map.Choice("rigid_ratios", {"merged", "rows"}, "merged") == "merged";
  }
  const double physics_steps = static_cast<double>(periods) * time.substeps;
  if (physics_steps > time.max_physics_steps) {
    map.Fail("duration_s",
             fmt::format("would take {:.3g} physics steps (duration_s / physics_step_s); the limit "
                         "is {:.3g} (simulation.max_physics_steps, at most {:.0e})",
                         physics_steps, time.max_physics_steps, kPhysicsStepsCeiling));
  }
  if (periods > kMaxControlSteps) {
    map.Fail("duration_s",
             fmt::format("would record {:.3g} control periods (duration_s / control_period_s); "
                         "the time series holds at most {:.0e} rows",
                         static_cast<double>(periods), static_cast<double>(kMaxControlSteps)));
  }
  map.Finish();
  return time;
}

Reference ReadReference(YamlMap map, PlantKind plant, const TimeConfig& time,
                        double steady_state_window_s) {
  const double latest = time.duration_s - steady_state_window_s;
  auto check_time = [&](YamlMap& item, double time_s) {
    // A relative allowance for the rounding of duration - window (0.12 - 0.02 > 0.1).
    if (time_s >= 0.0 && time_s <= latest + 1e-12 * time.duration_s) return;
    item.Fail("time_s",
              fmt::format("must be in [0, {:g}] s: a change of the reference must leave "
                          "metrics.steady_state_window_s = {:g} s before the end of the "
                          "run at {:g} s, got {:g}",
                          std::max(latest, 0.0), steady_state_window_s, time.duration_s, time_s));
  };
  Reference r;
  const std::string unit = UnitsOf(plant).edge;
  const std::string kind = map.Choice("type", {"step", "steps", "sine"}, std::nullopt);
  if (kind == "step") {
    r.kind = Reference::Kind::kStep;
    const double time_s = map.Number("time_s", 1.0, map.Range("time_s"));
    check_time(map, time_s);
    const auto amplitude = LoopQuantity(map, "amplitude", plant, LoopLevel(plant));
    if (!amplitude) MissingLoopQuantity(map, "amplitude", plant, "the step size");
    r.steps = {{time_s, *amplitude}};
  } else if (kind == "steps") {
    r.kind = Reference::Kind::kSteps;
    std::vector<YamlMap> items = map.MapList("steps");
    if (items.size() > kMaxReferenceSteps) {
      map.Fail("steps", fmt::format("at most {} steps, got {}", kMaxReferenceSteps, items.size()));
    }
    for (YamlMap& item : items) {
      Reference::Step step;
      step.time_s = item.Number("time_s", std::nullopt, item.Range("time_s"));
      check_time(item, step.time_s);
      const auto value = LoopQuantity(item, "value", plant, LoopLevel(plant));
      if (!value) MissingLoopQuantity(item, "value", plant, "the reference level");
      step.value = *value;
      if (!r.steps.empty() && !(step.time_s > r.steps.back().time_s)) {
        item.Fail("time_s", fmt::format("must be later than the previous step's {:g} s, got {:g}",
                                        r.steps.back().time_s, step.time_s));
      }
      item.Finish();
      r.steps.push_back(step);
    }
    if (r.steps.empty())
      map.Fail("steps", "missing; expected a list of {time_s, value_" + unit + "}");
  } else {
    r.kind = Reference::Kind::kSine;
    r.amplitude = LoopQuantity(map, "amplitude", plant, LoopLevel(plant)).value_or(0.0);
    r.offset = LoopQuantity(map, "offset", plant, LoopLevel(plant)).value_or(0.0);
    // Sampled once a control period, a tone at or above the Nyquist frequency is not a sine.
    const double nyquist_Hz = 0.5 / time.control_period_s;
    r.frequency_Hz = map.Number("frequency_Hz", std::nullopt);
    map.Require(r.frequency_Hz > 0.0 && r.frequency_Hz < nyquist_Hz, "frequency_Hz",
                fmt::format("in (0, {:g}) (below the Nyquist frequency 1 / (2 control_period_s))",
                            nyquist_Hz),
                r.frequency_Hz);
    r.start_s = map.Number("time_s", 1.0, map.Range("time_s"));
    check_time(map, r.start_s);
  }
  map.Finish();
  return r;
}

models::Disturbance ReadDisturbance(YamlMap map, double default_start_s, const TimeConfig& time) {
  models::Disturbance d;
  const std::string kind = map.Choice("type", {"none", "constant", "sine"}, "none");
  d.kind = kind == "constant" ? models::Disturbance::Kind::kConstant
           : kind == "sine"   ? models::Disturbance::Kind::kSine
                              : models::Disturbance::Kind::kNone;
  d.volts = map.Number("volts", 0.0, map.Range("volts"));
  // A start after the end is allowed: a short run of a scene (a video's first 0.2 s) simply ends
  // before its disturbance begins, and no metric pretends otherwise.
  d.start_s = map.Number("start_s", default_start_s, map.Range("start_s"));
  // Applied every physics step: below that rate's Nyquist frequency.
  const double nyquist_Hz = 0.5 / time.physics_step_s;
  d.frequency_Hz = map.Number("frequency_Hz", 0.0, FromBelow(0.0, nyquist_Hz));
  if (d.kind == models::Disturbance::Kind::kSine) {
    map.Require(d.frequency_Hz > 0.0, "frequency_Hz", "> 0", d.frequency_Hz);
  }
  map.Finish();
  return d;
}

MetricsConfig ReadMetrics(YamlMap map, PlantKind plant, const TimeConfig& time) {
  MetricsConfig m;
  const auto band = LoopQuantity(map, "settling_band", plant, LoopTolerance(plant, false));
  if (band) m.settling_band = *band;
  if (map.Has("settling_band_pct")) {
    if (band)
      map.Fail("settling_band_pct", "give either settling_band_pct or settling_band_deg, not both");
    m.settling_band_pct =
        map.Number("settling_band_pct", std::nullopt, map.Range("settling_band_pct"));
  } else {
    map.Number("settling_band_pct", 0.0);  // known key
    if (!band) m.settling_band_pct = 1.0;
  }
  // Windows at the end of the run, each at least one control period and inside the run.
  const Bounds inside = Closed(time.control_period_s, time.duration_s);
  m.steady_state_window_s = map.Number("steady_state_window_s", m.steady_state_window_s, inside);
  m.late_window_s = map.Number("late_window_s", m.late_window_s, inside);
  m.resolution_of_step =
      map.Number("resolution_of_step", m.resolution_of_step, map.Range("resolution_of_step"));
  m.record_raw_values = map.Choice("raw_values", {"omit", "record"}, "omit") == "record";
  if (map.Has("hunting_window_s")) {
    // At least 20 control periods: a cycle's regularity needs a few of its crossings.
    m.hunting_window_s = map.Number("hunting_window_s", std::nullopt,
                                    Closed(20.0 * time.control_period_s, time.duration_s));
  } else {
    map.Number("hunting_window_s", 0.0);  // known key
  }
  YamlMap specs = map.Map("specs");
  // Every spec is an upper limit: a negative one could never be met.
  auto optional_number = [&](const char* key) -> std::optional<double> {
    if (!specs.Has(key)) {
      specs.Number(key, 0.0);
      return std::nullopt;
    }
    return specs.Number(key, std::nullopt, specs.Range(key));
  };
  m.specs.settling_time_s = optional_number("settling_time_s");
  m.specs.overshoot_pct = optional_number("overshoot_pct");
  m.specs.rise_time_s = optional_number("rise_time_s");
  m.specs.disturbance_attenuation = optional_number("disturbance_attenuation");
  m.specs.noise_attenuation = optional_number("noise_attenuation");
  m.specs.hunting_pp_deg = optional_number("hunting_pp_deg");
  if (m.specs.hunting_pp_deg && plant != PlantKind::kServo) {
    specs.Fail("hunting_pp_deg",
               "the hunting spec is the servo's (the load's cycle in its gear "
               "play); this scene's plant has no gears");
  }
  m.specs.steady_state_error =
      LoopQuantity(specs, "steady_state_error", plant, LoopTolerance(plant, true));
  // The bands end below the control rate's Nyquist frequency, where the sampled loop ends.
  const Bounds below_nyquist{0.0, 0.5 / time.control_period_s, true, true};
  for (auto [key, value] : {std::pair{"disturbance_below_Hz", &m.specs.disturbance_below_Hz},
                            std::pair{"noise_above_Hz", &m.specs.noise_above_Hz}}) {
    if (specs.Has(key)) {
      *value = specs.Number(key, std::nullopt, below_nyquist);
    } else {
      specs.Number(key, 0.0);  // known key
    }
  }
  specs.Finish();
  map.Finish();
  return m;
}

Camera ReadCamera(YamlMap& map) {
  Camera camera;
  const std::string preset = map.Choice("camera", {"front", "top", "iso"}, "iso");
  camera.preset = preset == "front" ? CameraPreset::kFront
                  : preset == "top" ? CameraPreset::kTop
                                    : CameraPreset::kIso;
  auto point = [&](const char* key) -> std::optional<std::array<double, 3>> {
    const std::vector<double> p = map.NumberList(key, true);
    if (p.empty()) return std::nullopt;
    if (p.size() != 3)
      map.Fail(key, fmt::format("expected [x, y, z] in m, got {} numbers", p.size()));
    for (double x : p) {
      map.Require(std::abs(x) <= 100.0, key, "coordinates in [-100, 100] m", x);
    }
    return std::array<double, 3>{p[0], p[1], p[2]};
  };
  camera.eye = point("eye_m");
  camera.target = point("target_m");
  if (camera.eye.has_value() != camera.target.has_value()) {
    map.Fail(camera.eye ? "target_m" : "eye_m", "give eye_m and target_m together");
  }
  if (camera.eye && *camera.eye == *camera.target) {
    map.Fail("target_m", "must differ from eye_m: the camera needs a direction");
  }
  camera.field_of_view_deg =
      map.Number("field_of_view_deg", camera.field_of_view_deg, map.Range("field_of_view_deg"));
  return camera;
}

}  // namespace gearsim::sim
