#include "sim/study/study.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/analysis/backlash_prediction.h"
#include "sim/analysis/rest_play.h"
#include "sim/batch/batch.h"
#include "sim/core/errors.h"
#include "sim/core/exit_codes.h"
#include "sim/core/gear_errors.h"
#include "sim/core/units.h"
#include "sim/run/limit_cycle.h"
#include "sim/run/video_export.h"
#include "sim/scenario/plant_descriptor.h"
#include "sim/scenario/scenario_loader.h"
#include "sim/study/study_report.h"

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;

// SplitMix64: a point's kick from the study's seed and the point's place, the same everywhere.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double Unit(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

double KickOf(const StudyOptions& o, std::size_t controller, std::size_t play) {
  const std::uint64_t base = Mix(o.seed ^ Mix(controller * 1000003ull + play));
  const double size = o.kick_deg_s * (0.5 + 0.5 * Unit(Mix(base)));
  return Unit(Mix(base + 1)) < 0.5 ? -size : size;
}

}  // namespace

StudyMeasurement MeasureStudyRun(const ScenarioConfig& config, const RunResult& result,
                                 double window_s, const std::string& mesh) {
  const std::vector<double>& t = result.recorder.times();
  const std::vector<double> y = result.recorder.Column("y_deg");
  const double window_start = config.time.duration_s - window_s;
  StudyMeasurement m;
  m.cycle = DetectLimitCycle(t, y, window_start, kRestAmplitude_deg);
  const std::vector<double> impacts = result.recorder.Column(mesh + ".impacts");
  const auto first = std::lower_bound(t.begin(), t.end(), window_start) - t.begin();
  m.late_impacts = impacts.back() - impacts[first];
  const double step = config.reference.step_time_s();
  for (std::size_t i = 0; i < t.size(); i += 2) {
    if (t[i] >= step - 0.05 && t[i] <= step + 0.6) m.step_trace.push_back({t[i] - step, y[i]});
  }
  return m;
}

std::vector<std::string> OverridesAtValue(const StudyOptions& o, const StudyRow& row,
                                          double value) {
  // Only a grade's overrides depend on the scene (its wheels' module and diameter): the others
  // need no load of it, once per step of the tolerance's bisection.
  auto at = [&](double v) {
    return o.quantity == StudyQuantity::kGrade
               ? ValueOverrides(o, LoadScenario(row.scene, row.overrides), v)
               : SweptOverrides(o, v);
  };
  const std::vector<std::string> was = at(row.value);
  std::vector<std::string> overrides;
  for (const std::string& entry : row.overrides)
    if (std::find(was.begin(), was.end(), entry) == was.end()) overrides.push_back(entry);
  for (const std::string& entry : at(value)) overrides.push_back(entry);
  return overrides;
}

namespace {

models::Mesh SweptMeshId(const std::string& mesh) {
  return mesh == "load_sensor" ? models::Mesh::kLoadSensor : models::Mesh::kMotorLoad;
}

const models::MeshSpec& SweptMesh(const ScenarioConfig& config, const std::string& mesh) {
  return config.servo().train.mesh(SweptMeshId(mesh));
}

std::optional<double> OptionalNumber(const nlohmann::json& object, const char* key) {
  if (!object.contains(key) || !object[key].is_number()) return std::nullopt;
  return object[key].get<double>();
}

struct ControllerPlan {
  std::string name, scene;
  Sweep sweep;
  std::vector<double> kicks;
};

// The outer wheel of a mesh, the one its thinning and an equivalent backlash_deg belong to.
std::string OuterWheel(const std::string& mesh) {
  return mesh == "load_sensor" ? "sensor" : "motor";
}

// What every point sets besides the value. A play swept in a teeth mesh becomes the outer wheel's
// thinning (the scene's is dropped). A tolerance or a wheel's error swept leaves the play to the
// teeth (backlash_deg 0) and, unless the thinning is swept, pins the outer wheel's thinning to the
// scene's own (which backlash_deg may have given), so only the swept quantity moves. The set
// point moves nothing of the wheels.
std::vector<std::string> PinnedGeometry(const StudyOptions& o, const ScenarioConfig& base,
                                        const std::string& scene) {
  const models::MeshSpec& mesh = SweptMesh(base, o.mesh);
  const bool teeth = mesh.law == models::ContactLaw::kTeeth;
  if (o.quantity == StudyQuantity::kSetPoint) return {};
  if (o.quantity == StudyQuantity::kPlay) {  // a teeth mesh's play becomes the outer thinning
    if (!teeth) return {};
    return {fmt::format("plant.gears.{}.thinning_mm=0", OuterWheel(o.mesh))};
  }
  if (!teeth) {
    throw ConfigError(scene, fmt::format("plant.meshes.{}.law", o.mesh),
                      fmt::format("sweeping {} needs law: teeth in this mesh (the dead-zone and "
                                  "elastic laws take backlash_deg: use --play-deg)",
                                  SweptKeyOf(o).column));
  }
  std::vector<std::string> pinned = {fmt::format("plant.meshes.{}.backlash_deg=0", o.mesh)};
  if (o.quantity != StudyQuantity::kThinning) {
    const models::GearSpec& outer = base.servo().train.gear(
        o.mesh == "load_sensor" ? models::Body::kSensorGear : models::Body::kMotorGear);
    pinned.push_back(fmt::format("plant.gears.{}.thinning_mm={:.17g}", OuterWheel(o.mesh),
                                 outer.thinning_m * 1e3));
  }
  return pinned;
}

ControllerPlan PlanFor(const StudyOptions& o, std::size_t index, double* kick_time_s) {
  ControllerPlan plan;
  plan.scene = o.scenes[index];
  const ScenarioConfig base = LoadScenario(plan.scene, o.overrides);
  if (!DescriptorOf(base).has_gear_train()) {
    throw ConfigError(plan.scene, "plant.type", "the backlash study needs a servo scene");
  }
  plan.name = base.name.empty() ? fs::path(plan.scene).stem().string() : base.name;
  const double step = base.reference.step_time_s();
  const double window_start = base.time.duration_s - o.window_s;
  if (!(window_start > step + 0.3)) {
    throw ConfigError("--window-s", "window_s",
                      fmt::format("the late window must start at least 0.3 s after the step at "
                                  "{} s (the run lasts {} s)",
                                  step, base.time.duration_s));
  }
  *kick_time_s = KickBeforeWindow_s(window_start, step);
  if (o.quantity == StudyQuantity::kSetPoint &&
      !(base.reference.kind == Reference::Kind::kStep && base.reference.steps.size() == 1)) {
    throw ConfigError(plan.scene, "reference.type",
                      "--set-point-deg moves a step's amplitude_deg (the step starts at 0): "
                      "expected reference.type: step");
  }
  const std::vector<std::string> keys = SweptKeyOf(o).keys;
  const std::vector<std::string> pinned = PinnedGeometry(o, base, plan.scene);
  plan.sweep.file = "(gearsim study backlash)";
  plan.sweep.name = plan.name;
  plan.sweep.base_scene = plan.scene;
  plan.sweep.keys = keys;
  plan.sweep.keys.push_back("plant.load_kick.speed_deg_s");
  for (std::size_t i = 0; i < o.values.size(); ++i) {
    plan.kicks.push_back(KickOf(o, index, i));
    const std::vector<std::string> at_value = ValueOverrides(o, base, o.values[i]);
    for (const bool kicked : {false, true}) {
      SweepPoint p;
      p.index = plan.sweep.points.size();
      const double kick = kicked ? plan.kicks.back() : 0.0;
      for (const std::string& key : keys) p.values.emplace_back(key, o.values[i]);
      p.values.emplace_back("plant.load_kick.speed_deg_s", kick);
      p.overrides = o.overrides;
      p.overrides.insert(p.overrides.end(), pinned.begin(), pinned.end());
      p.overrides.insert(p.overrides.end(), at_value.begin(), at_value.end());
      if (kicked) {
        p.overrides.push_back(fmt::format("plant.load_kick.time_s={}", *kick_time_s));
        p.overrides.push_back(fmt::format("plant.load_kick.speed_deg_s={}", kick));
      }
      plan.sweep.points.push_back(p);
    }
  }
  return plan;
}

// A point in the report's words: "1 deg of play", or the tolerance and the play it gave.
std::string PointText(const StudyOptions& o, const StudyRow& row) {
  if (o.quantity == StudyQuantity::kPlay) return fmt::format("{} deg of play", row.value);
  const SweptKey k = SweptKeyOf(o);
  return fmt::format("{} = {} ({:.4f} deg of play{})", k.column, k.With(row.value), row.play_deg,
                     o.quantity == StudyQuantity::kSetPoint ? " there" : "");
}

double CyclePeakToPeak(const StudyRun& run) {
  return run.hunts() ? run.measured->cycle.peak_to_peak : 0.0;
}

double SettlingOrWorst(const StudyRun& run) { return run.settling_time_s.value_or(1e300); }

}  // namespace

nlohmann::json ToJson(const StudyMeasurement& m) {
  const LimitCycle& c = m.cycle;
  return {{"limit_cycle",
           {{"found", c.found},
            {"verdict", c.verdict},
            {"pp_deg", c.peak_to_peak},
            {"first_harmonic_deg", c.first_harmonic},
            {"period_s", c.period_s},
            {"cycles", c.cycles}}},
          {"late_impacts", m.late_impacts},
          {"step_trace", m.step_trace}};
}

StudyRun StudyRunFromResult(const nlohmann::json& r) {
  StudyRun run;
  run.status = r.value("status", "");
  run.reason = r.value("reason", "");
  if (r.contains("metrics")) {
    const nlohmann::json& m = r["metrics"];
    run.settling_time_s = OptionalNumber(m, "settling_time_s");
    run.overshoot_pct = OptionalNumber(m, "overshoot_pct");
    run.steady_state_error_deg = OptionalNumber(m, "steady_state_error_deg");
    run.iae = OptionalNumber(m, "iae");
  }
  if (r.contains("extra")) {
    const nlohmann::json& e = r["extra"];
    const nlohmann::json& c = e.at("limit_cycle");
    StudyMeasurement m;
    m.cycle.found = c.at("found");
    m.cycle.verdict = c.at("verdict");
    m.cycle.peak_to_peak = c.at("pp_deg");
    m.cycle.first_harmonic = c.at("first_harmonic_deg");
    m.cycle.period_s = c.at("period_s");
    m.cycle.cycles = c.at("cycles");
    m.late_impacts = e.at("late_impacts");
    m.step_trace = e.at("step_trace").get<std::vector<std::array<double, 2>>>();
    run.measured = m;
  }
  return run;
}

int ExitCodeOf(const StudyResult& result) {
  int code = kExitDone;
  for (const StudyRow& row : result.rows) {
    for (const StudyRun* run : {&row.nominal, &row.perturbed}) {
      code = WorseExitCode(code, ExitCodeOfStatus(run->status));
    }
  }
  return code;
}

std::string SweptKey::keys_text(const char* quote) const {
  std::string text;
  for (const std::string& key : keys) {
    text += fmt::format("{}{}{}{}", text.empty() ? "" : ", ", quote, key, quote);
  }
  return text;
}

std::string SweptKey::With(double value) const {
  return unit.empty() ? fmt::format("{}", value) : fmt::format("{} {}", value, unit);
}

namespace {

// The wheels of a mesh, driver first.
std::vector<std::string> MeshWheels(const std::string& mesh) {
  if (mesh == "load_sensor") return {"load", "sensor"};
  return {"motor", "load"};
}

std::vector<std::string> WheelsOf(const StudyOptions& o) {
  return o.wheels.empty() ? MeshWheels(o.mesh) : o.wheels;
}

std::string WheelsText(const std::vector<std::string>& wheels) {
  std::string text;
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    text += (i == 0 ? "" : (i + 1 == wheels.size() ? " and " : ", ")) + wheels[i];
  }
  return text + (wheels.size() == 1 ? " gear" : " gears");
}

models::Body WheelBody(const std::string& wheel) {
  if (wheel == "motor") return models::Body::kMotorGear;
  return wheel == "load" ? models::Body::kLoadGear : models::Body::kSensorGear;
}

std::vector<std::string> WheelKeys(const StudyOptions& o, const std::string& key) {
  std::vector<std::string> keys;
  for (const std::string& wheel : WheelsOf(o)) {
    keys.push_back(fmt::format("plant.gears.{}.{}", wheel, key));
  }
  return keys;
}

}  // namespace

SweptKey SweptKeyOf(const StudyOptions& o) {
  const std::string& mesh = o.mesh;
  switch (o.quantity) {
    case StudyQuantity::kCentreDistanceError:
      return {{fmt::format("plant.meshes.{}.centre_distance_error_mm", mesh)},
              "centre_distance_error_mm",
              "centre-distance error (mm)",
              "mm"};
    case StudyQuantity::kThinning:
      return {{fmt::format("plant.gears.{}.thinning_mm", OuterWheel(mesh))},
              "thinning_mm",
              fmt::format("tooth thinning of the {} gear (mm)", OuterWheel(mesh)),
              "mm"};
    case StudyQuantity::kRunout:
      return {WheelKeys(o, "runout_mm"), "runout_mm",
              fmt::format("runout F_r of the {} (mm)", WheelsText(WheelsOf(o))), "mm"};
    case StudyQuantity::kGrade:
      return {WheelKeys(o, "accuracy_grade"), "accuracy_grade",
              fmt::format("ISO 1328-1 accuracy grade of the {}", WheelsText(WheelsOf(o))), ""};
    case StudyQuantity::kSetPoint:
      return {{"reference.amplitude_deg"}, "set_point_deg", "set point (deg of load angle)", "deg"};
    case StudyQuantity::kPlay:
      break;
  }
  return {{fmt::format("plant.meshes.{}.backlash_deg", mesh)}, "play_deg", "play (deg)", "deg"};
}

std::vector<std::string> SweptOverrides(const StudyOptions& o, double value) {
  std::vector<std::string> overrides;
  for (const std::string& key : SweptKeyOf(o).keys) {
    overrides.push_back(fmt::format("{}={}", key, value));  // the shortest exact decimal
  }
  return overrides;
}

std::vector<std::string> ValueOverrides(const StudyOptions& o, const ScenarioConfig& base,
                                        double value) {
  std::vector<std::string> overrides = SweptOverrides(o, value);
  if (o.quantity != StudyQuantity::kGrade) return overrides;
  // The grade's tolerances given as the keys they set: a runout or pitch deviation the scene
  // gives itself would outrank the grade.
  for (const std::string& wheel : WheelsOf(o)) {
    const models::GearSpec& gear = base.servo().train.gear(WheelBody(wheel));
    const Iso1328Tolerances t =
        Iso1328(static_cast<int>(value), gear.module_m, 2.0 * gear.reference_radius_m());
    overrides.push_back(fmt::format("plant.gears.{}.runout_mm={}", wheel, MToMm(t.runout_m)));
    overrides.push_back(
        fmt::format("plant.gears.{}.pitch_deviation_mm={}", wheel, MToMm(t.single_pitch_m)));
  }
  return overrides;
}

std::vector<double> ParseSweepRange(const std::string& text, const std::string& flag,
                                    bool signed_values) {
  double start = 0.0, stop = 0.0, step = 0.0;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  const bool parsed = static_cast<bool>(in >> start >> c1 >> stop >> c2 >> step) && in.eof() &&
                      c1 == ':' && c2 == ':';
  if (!parsed || !(signed_values || start >= 0.0) || !std::isfinite(start) || !(stop >= start) ||
      !std::isfinite(stop) || !(step > 0.0) || (stop - start) / step > 10000) {
    std::string key = flag.substr(flag.find_first_not_of('-'));
    std::replace(key.begin(), key.end(), '-', '_');
    throw ConfigError(
        flag + " " + text, key,
        fmt::format("expected START:STOP:STEP with {}START <= STOP, STEP > 0 and at "
                    "most 10000 values, e.g. {}",
                    signed_values ? "" : "0 <= ", signed_values ? "-0.02:0.04:0.01" : "0:2:0.1"));
  }
  std::vector<double> values;
  const long count = std::lround(std::floor((stop - start) / step + 1e-9)) + 1;
  for (long i = 0; i < count; ++i) {
    // Rounded to 12 digits, so 0.1 steps give 0.3, not 0.30000000000000004.
    values.push_back(std::round((start + i * step) * 1e12) / 1e12);
  }
  return values;
}

namespace {

void CheckStudyOptions(const StudyOptions& o) {
  if (o.scenes.empty()) throw ConfigError("study backlash", "scenes", "expected a scene");
  if (o.values.empty()) throw ConfigError("study backlash", "values", "expected values to sweep");
  if (!(o.kick_deg_s > 0.0)) throw ConfigError("--kick-deg-s", "kick_deg_s", "expected > 0");
  if (!(o.window_s >= 0.1)) {
    throw ConfigError("--window-s", "window_s", "expected >= 0.1 s (a few periods of a cycle)");
  }
  for (double g : o.map_gain_scales) {
    if (!(g > 0.0)) throw ConfigError("--map-gain-scale", "map_gain_scale", "expected scales > 0");
  }
  for (double e : o.map_restitutions) {
    if (!(e >= 0.0 && e <= 1.0)) {
      throw ConfigError("--map-restitution", "map_restitution", "expected values in [0, 1]");
    }
  }
  if (o.max_cycle_deg && !(*o.max_cycle_deg > 0.0 && std::isfinite(*o.max_cycle_deg))) {
    throw ConfigError("--max-cycle-deg", "max_cycle_deg",
                      "expected a peak to peak > 0 deg (of load angle)");
  }
  if (o.max_cycle_deg && o.quantity == StudyQuantity::kSetPoint) {
    throw ConfigError("--max-cycle-deg", "max_cycle_deg",
                      "the set point is no tolerance to bound: sweep --runout-mm or --grade with "
                      "--max-cycle-deg for the answer at every set point");
  }
  if (o.quantity == StudyQuantity::kGrade) {
    for (double v : o.values) {
      if (v != std::round(v) || v < 1 || v > 11) {
        throw ConfigError("--grade", "grade",
                          fmt::format("expected ISO 1328-1 classes 1 to 11 (whole numbers, e.g. "
                                      "5:9:1), got {}",
                                      v));
      }
    }
  }
  const std::vector<std::string> mine = MeshWheels(o.mesh);
  for (const std::string& wheel : o.wheels) {
    if (std::find(mine.begin(), mine.end(), wheel) == mine.end()) {
      throw ConfigError("--wheels", "wheels",
                        fmt::format("{} is not a wheel of the {} mesh (its wheels: {} and {})",
                                    wheel, o.mesh, mine[0], mine[1]));
    }
  }
  if (!o.wheels.empty() && !SweepsWheelErrors(o.quantity)) {
    throw ConfigError("--wheels", "wheels", "names the wheels of --runout-mm or --grade");
  }
}

// Where the study's runs stand, over every controller, for its progress and its messages.
struct StudyCount {
  std::size_t total = 0, before = 0, already_before = 0;
};

// One controller's runs: a batch folder under OUT/runs/, its errors said as the study's.
std::vector<nlohmann::json> RunPlan(const StudyOptions& o, const ControllerPlan& plan,
                                    StudyCount& count) {
  std::size_t plan_already_done = 0;
  BatchOptions batch;
  batch.out = o.out / "runs" / plan.name;
  batch.report = false;
  batch.jobs = o.jobs;
  batch.extra = [&](const ScenarioConfig& config, const RunResult& run) {
    return ToJson(MeasureStudyRun(config, run, o.window_s, o.mesh));
  };
  if (o.progress) {
    batch.progress = [&](const Progress& p) {
      plan_already_done = p.already_done;
      o.progress({count.before + p.done, count.total, count.already_before + p.already_done});
    };
  }
  try {
    RunBatch(plan.sweep, batch);
  } catch (const ConfigError& e) {
    if (e.key() != "--out") throw;
    // The folder the user named, not the batch inside it.
    if (e.problem().rfind("holds the batch of another sweep", 0) != 0) {
      throw ConfigError(o.out.string(), "--out", e.problem());
    }
    throw ConfigError(
        o.out.string(), "--out",
        fmt::format("holds a study of other points or controllers ({} has runs this "
                    "study's {} lack); a study may add values to a folder, not drop them: give "
                    "another --out, or remove the folder to start over",
                    (fs::path("runs") / plan.name).string(), plan.sweep.points.size()));
  } catch (const UnfinishedError& e) {
    // The study's own folder and count, not the inner batch's.
    throw UnfinishedError(
        fmt::format("{} of {} runs of the study done (kept in {}); the same command resumes "
                    "with the other {}",
                    count.before + e.done(), count.total, o.out.string(),
                    count.total - count.before - e.done()),
        count.before + e.done(), count.total, e.interrupted());
  }
  count.before += plan.sweep.points.size();
  count.already_before += plan_already_done;
  return ReadBatchResults(batch.out);
}

// The rows of one controller: each value's two runs beside its predictions (the kick does not
// change the loop: one prediction per value, from the point as it ran).
void AddRows(const StudyOptions& o, const ControllerPlan& plan,
             const std::vector<nlohmann::json>& runs, std::vector<StudyRow>& rows) {
  for (std::size_t i = 0; i < o.values.size(); ++i) {
    StudyRow row;
    row.controller = plan.name;
    row.scene = plan.scene;
    row.value = o.values[i];
    row.overrides = plan.sweep.points[2 * i].overrides;
    row.nominal = StudyRunFromResult(runs[2 * i]);
    row.perturbed = StudyRunFromResult(runs[2 * i + 1]);
    row.kick_deg_s = plan.kicks[i];
    const ScenarioConfig config = LoadScenario(plan.scene, row.overrides);
    row.mesh = SweptMesh(config, o.mesh);
    // A tolerance's play is computed from the teeth (at the set point, where the wheels' runout
    // makes it change along the revolution); a swept play is the value as given.
    const models::Mesh mesh = SweptMeshId(o.mesh);
    row.play_deg = o.quantity == StudyQuantity::kPlay ? row.value
                                                      : RadToDeg(RestPlayOf(config, mesh).play_rad);
    row.set_point_deg = RadToDeg(SetPointOf(config.reference));
    row.play_min_deg = row.play_max_deg = row.play_deg;
    for (const PlayAtAngle& p : models::PlayAlongRevolutionOf(config.servo().train, mesh)) {
      row.play_min_deg = std::min(row.play_min_deg, RadToDeg(p.play_rad));
      row.play_max_deg = std::max(row.play_max_deg, RadToDeg(p.play_rad));
    }
    row.prediction = PredictBacklashCycle(config);
    HuntingSearch search;
    search.kicks_rad_s = DefaultKicks_rad_s();
    search.kicks_rad_s.insert(search.kicks_rad_s.begin(), DegToRad(row.kick_deg_s));
    row.hunting = PredictHuntingCycles(config, search);
    if (SweepsWheelErrors(o.quantity) && row.hunting.available) {
      row.worst = WorstOverRevolution(config, DegToRad(std::abs(row.kick_deg_s)), o.jobs);
    }
    rows.push_back(row);
  }
}

struct WorstCase {
  const StudyRow* row = nullptr;
  bool perturbed = false;
  std::string text;
};

// The largest hunting cycle (peak to peak), or without one the slowest to settle.
WorstCase FindWorstCase(const StudyOptions& o, const std::vector<StudyRow>& rows) {
  WorstCase w;
  double worst_pp = 0.0;
  for (const StudyRow& row : rows) {
    for (const bool kicked : {false, true}) {
      const double pp = CyclePeakToPeak(kicked ? row.perturbed : row.nominal);
      if (pp > worst_pp) {
        worst_pp = pp;
        w.row = &row;
        w.perturbed = kicked;
      }
    }
  }
  if (w.row) {
    w.text = fmt::format("{} at {}{}: a limit cycle of {:.4g} deg peak to peak", w.row->controller,
                         PointText(o, *w.row), w.perturbed ? " after the kick" : "", worst_pp);
    return w;
  }
  for (const StudyRow& row : rows) {
    if (!w.row || SettlingOrWorst(row.nominal) > SettlingOrWorst(w.row->nominal)) w.row = &row;
  }
  w.text = fmt::format("{} at {}: the slowest to settle (no limit cycle anywhere)",
                       w.row->controller, PointText(o, *w.row));
  return w;
}

// OUT/worst.mp4, with `gearsim run --video`'s settings.
fs::path ExportWorstVideo(const StudyOptions& o, const WorstCase& w, double kick_time_s) {
  std::vector<std::string> overrides = w.row->overrides;
  if (w.perturbed) {
    overrides.push_back(fmt::format("plant.load_kick.time_s={}", kick_time_s));
    overrides.push_back(fmt::format("plant.load_kick.speed_deg_s={}", w.row->kick_deg_s));
  }
  const ScenarioConfig config = LoadScenario(w.row->scene, overrides);
  ExportOptions video;
  video.video = o.out / "worst.mp4";
  video.camera = config.camera;
  RunScenarioWithPictures(config, video);
  return *video.video;
}

}  // namespace

StudyResult RunBacklashStudy(const StudyOptions& o) {
  CheckStudyOptions(o);
  std::vector<ControllerPlan> plans;
  double kick_time_s = 0.0;
  for (std::size_t i = 0; i < o.scenes.size(); ++i) plans.push_back(PlanFor(o, i, &kick_time_s));
  for (std::size_t i = 0; i < plans.size(); ++i) {  // names are folders: make them unique
    for (std::size_t j = 0; j < i; ++j) {
      if (plans[j].name == plans[i].name) plans[i].name += fmt::format("_{}", i + 1);
    }
  }
  StudyResult result;
  StudyCount count;
  for (const ControllerPlan& plan : plans) count.total += plan.sweep.points.size();
  for (const ControllerPlan& plan : plans) AddRows(o, plan, RunPlan(o, plan, count), result.rows);
  const WorstCase worst = FindWorstCase(o, result.rows);
  result.worst_case = worst.text;
  if (o.video_worst) result.worst_video = ExportWorstVideo(o, worst, kick_time_s);
  result.maps = ComputeCycleMaps(o, result.rows);
  result.tolerances = AnswerTolerance(o, result.rows, kick_time_s);
  WriteStudyReport(o, result, kick_time_s);
  return result;
}

}  // namespace gearsim::sim
