#include "sim/study/cycle_maps.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>

#include "models/servo/play_probe.h"
#include "sim/analysis/hunting_cycles.h"
#include "sim/analysis/rest_play.h"
#include "sim/core/errors.h"
#include "sim/core/units.h"
#include "sim/run/run_scenario.h"
#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/scenario_loader.h"
#include "sim/study/study.h"

namespace gearsim::sim {
namespace {

// The bisection stops when its bracket is this share of the swept step it started from.
constexpr double kBracketShare = 1.0 / 1024.0;

// Runs task(i) for i in [0, count) on `jobs` threads; the first exception is rethrown.
template <typename Task>
void InParallel(std::size_t count, int jobs, const Task& task) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  auto worker = [&] {
    for (std::size_t i = next++; i < count && !failed; i = next++) {
      try {
        task(i);
      } catch (...) {
        if (!failed.exchange(true)) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(count)));
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

std::vector<const StudyRow*> RowsOf(const std::vector<StudyRow>& rows, const std::string& name) {
  std::vector<const StudyRow*> mine;
  for (const StudyRow& row : rows)
    if (row.controller == name) mine.push_back(&row);
  return mine;
}

std::vector<std::string> ControllerNames(const std::vector<StudyRow>& rows) {
  std::vector<std::string> names;
  for (const StudyRow& row : rows)
    if (std::find(names.begin(), names.end(), row.controller) == names.end())
      names.push_back(row.controller);
  return names;
}

// The configuration of one cell: the point as the study ran it, with the restitution or the gain
// scale of the map's row.
ScenarioConfig CellConfig(const StudyOptions& o, const StudyRow& row, MapAxis axis, double y) {
  std::vector<std::string> overrides = row.overrides;
  if (axis == MapAxis::kRestitution)
    overrides.push_back(fmt::format("plant.meshes.{}.restitution={:.17g}", o.mesh, y));
  ScenarioConfig config = LoadScenario(row.scene, overrides);
  if (axis == MapAxis::kGainScale) DescriptorOf(config.controller).ScaleGains(config.controller, y);
  return config;
}

CycleMap MapOf(const StudyOptions& o, const std::vector<const StudyRow*>& rows, MapAxis axis,
               const std::vector<double>& ys) {
  CycleMap map;
  map.controller = rows.front()->controller;
  map.axis = axis;
  for (const StudyRow* row : rows) map.x.push_back(row->value);
  map.y = ys;
  map.pp_deg.assign(ys.size(), std::vector<std::optional<double>>(rows.size()));
  HuntingSearch search;
  search.kicks_rad_s = MapKicks_rad_s();
  InParallel(ys.size() * rows.size(), o.jobs, [&](std::size_t cell) {
    const std::size_t iy = cell / rows.size(), ix = cell % rows.size();
    const std::optional<double> pp =
        LargestCyclePp_rad(CellConfig(o, *rows[ix], axis, ys[iy]), search);
    if (pp) map.pp_deg[iy][ix] = RadToDeg(*pp);
  });
  for (const auto& line : map.pp_deg) {
    for (const std::optional<double>& pp : line) {
      if (!pp) {
        ++map.unavailable;
      } else {
        (*pp > 0.0 ? map.cycles : map.rests) += 1;
      }
    }
  }
  return map;
}

// The predicted cycle at `value` of the swept quantity, for the tolerance's bisection: at the
// scene's set point, or for the wheels' errors at every set point of the revolution.
RevolutionWorst ProbeAt(const StudyOptions& o, const StudyRow& row, double value) {
  const ScenarioConfig config = LoadScenario(row.scene, OverridesAtValue(o, row, value));
  const double preferred = DegToRad(std::abs(row.kick_deg_s));
  return SweepsWheelErrors(o.quantity) ? WorstOverRevolution(config, preferred, o.jobs)
                                       : LargestCycleAt(config, preferred);
}

// The cycle the tolerance's scan judges a row by.
double ScannedPp_deg(const StudyRow& row) {
  if (row.worst) return row.worst->pp_deg;
  const HuntingCycle* c = row.hunting.largest_attracting();
  return c ? RadToDeg(c->pp_rad) : 0.0;
}

// The wheels as made at the confirming run's set point: the play probe's play there (Bullet's
// check of the computed play) and the exact map's cycle at that play.
void AddAsMade(const ScenarioConfig& config, ToleranceAnswer& a) {
  const models::GearTrainParams& train = config.servo().train;
  const int load = static_cast<int>(models::Body::kLoadGear);
  const double body_angle = models::RatiosToLoad(train)[load] * SetPointOf(config.reference);
  const double probed =
      models::MeasurePlay(train, models::Mesh::kMotorLoad, config.time.physics_step_s, body_angle)
          .play_rad();
  ScenarioConfig one_play = config;
  models::GearTrainParams& perfect = one_play.servo().train;
  for (models::GearSpec* gear : {&perfect.motor_gear, &perfect.load_gear}) {
    gear->runout_m = gear->pitch_deviation_m = 0.0;
    gear->tooth_position_m.clear();
  }
  perfect.motor_load.backlash_rad = probed;
  a.probed_play_deg = RadToDeg(probed);
  a.probed_map_pp_deg = LargestCycleAt(one_play, DegToRad(std::abs(a.confirm_kick_deg_s))).pp_deg;
}

ToleranceAnswer AnswerFor(const StudyOptions& o, const std::vector<const StudyRow*>& rows,
                          double kick_time_s) {
  ToleranceAnswer a;
  a.controller = rows.front()->controller;
  a.bound_deg = *o.max_cycle_deg;
  for (const StudyRow* row : rows) {
    if (!row->hunting.available && row->play_deg > 0.0) {
      throw ConfigError(row->scene, "--max-cycle-deg",
                        "the tolerance answer needs the exact map: " + row->hunting.note);
    }
  }
  const auto over = std::find_if(rows.begin(), rows.end(), [&](const StudyRow* row) {
    return ScannedPp_deg(*row) >= a.bound_deg;
  });
  if (over == rows.begin()) return a;  // the first swept value is already above the bound
  const StudyRow& below = **(over - 1);
  double lo = below.value;
  RevolutionWorst at_lo;
  at_lo.pp_deg = ScannedPp_deg(below);
  if (over == rows.end()) {
    a.above_all = true;
  } else {
    double hi = (*over)->value;
    a.first_over_pp_deg = ScannedPp_deg(**over);
    // A grade has no values between its classes: the bracket is the step between two.
    const double target = o.quantity == StudyQuantity::kGrade ? hi - lo : kBracketShare * (hi - lo);
    while (hi - lo > target) {
      const double mid = 0.5 * (lo + hi);
      const RevolutionWorst p = ProbeAt(o, below, mid);
      ++a.bisections;
      if (p.pp_deg >= a.bound_deg) {
        hi = mid;
        a.first_over_pp_deg = p.pp_deg;
      } else {
        lo = mid;
        at_lo = p;
      }
    }
    a.first_over_value = hi;
    a.bracket = hi - lo;
  }
  if (a.bisections == 0 || at_lo.kick_rad_s == 0.0) at_lo = ProbeAt(o, below, lo);
  a.largest_value = lo;
  a.predicted_pp_deg = at_lo.pp_deg;
  // The confirming run: the point at the answer, kicked as the map's largest cycle was reached
  // (the study's kick when every kick rests there).
  a.confirm_kick_deg_s = at_lo.kick_rad_s != 0.0 ? RadToDeg(at_lo.kick_rad_s) : below.kick_deg_s;
  std::vector<std::string> overrides = OverridesAtValue(o, below, lo);
  overrides.push_back(fmt::format("plant.load_kick.time_s={}", kick_time_s));
  overrides.push_back(fmt::format("plant.load_kick.speed_deg_s={:.17g}", a.confirm_kick_deg_s));
  ScenarioConfig config = LoadScenario(below.scene, overrides);
  if (SweepsWheelErrors(o.quantity)) config = AtSetPoint(config, DegToRad(at_lo.set_point_deg));
  a.set_point_deg = RadToDeg(SetPointOf(config.reference));
  a.play_deg = RadToDeg(RestPlayOf(config).play_rad);
  if (SweepsWheelErrors(o.quantity)) AddAsMade(config, a);
  try {
    const StudyMeasurement m = MeasureStudyRun(config, RunScenario(config), o.window_s, o.mesh);
    a.confirm_status = "ok";
    a.confirmed_pp_deg = m.cycle.found ? m.cycle.peak_to_peak : 0.0;
    a.run_below_bound = a.confirmed_pp_deg < a.bound_deg;
    a.prediction_confirmed = a.predicted_pp_deg > 0.0
                                 ? std::abs(a.confirmed_pp_deg - a.predicted_pp_deg) <=
                                       kToleranceAgreement * a.predicted_pp_deg
                                 : a.confirmed_pp_deg == 0.0;
  } catch (const std::exception& e) {
    a.confirm_status = std::string("error: ") + e.what();
  }
  return a;
}

}  // namespace

RevolutionWorst LargestCycleAt(const ScenarioConfig& config, double preferred_kick_rad_s) {
  HuntingSearch search;
  search.kicks_rad_s = DefaultKicks_rad_s();
  const HuntingPrediction p = PredictHuntingCycles(config, search);
  RevolutionWorst worst;
  worst.set_point_deg = RadToDeg(SetPointOf(config.reference));
  worst.play_deg = RadToDeg(RestPlayOf(config).play_rad);
  const HuntingCycle* largest = p.largest_attracting();
  if (!largest) return worst;
  worst.pp_deg = RadToDeg(largest->pp_rad);
  double nearest = std::numeric_limits<double>::infinity();
  for (const KickOutcome& k : p.kicks) {
    const double distance = std::abs(std::log(std::abs(k.kick_rad_s) / preferred_kick_rad_s));
    if (k.cycle >= 0 && &p.cycles[k.cycle] == largest && distance < nearest) {
      worst.kick_rad_s = k.kick_rad_s;
      nearest = distance;
    }
  }
  return worst;
}

ScenarioConfig AtSetPoint(const ScenarioConfig& config, double set_point_rad) {
  GEARSIM_DEMAND(config.reference.kind != Reference::Kind::kSine &&
                 !config.reference.steps.empty());
  ScenarioConfig moved = config;
  moved.reference.steps.back().value = set_point_rad;
  return moved;
}

std::vector<double> RevolutionSetPoints_rad(const ScenarioConfig& config) {
  const models::GearTrainParams& train = config.servo().train;
  const std::vector<PlayAtAngle> along =
      models::PlayAlongRevolutionOf(train, models::Mesh::kMotorLoad);
  if (along.empty()) return {SetPointOf(config.reference)};
  auto [tight, loose] = std::minmax_element(
      along.begin(), along.end(),
      [](const PlayAtAngle& a, const PlayAtAngle& b) { return a.play_rad < b.play_rad; });
  // The load's angle where the driven (load) gear has turned by theta.
  const int load = static_cast<int>(models::Body::kLoadGear);
  const double per_turn = models::PhysicalSense()[load] * models::RatiosToLoad(train)[load];
  std::vector<double> places = {tight->driven_angle_rad, loose->driven_angle_rad};
  for (int k = 1; k <= kRevolutionPlaces; ++k) places.push_back(2.0 * kPi * k / kRevolutionPlaces);
  std::vector<double> set_points;
  for (double theta : places) {
    double load_angle = std::remainder(theta / per_turn, 2.0 * kPi);
    if (load_angle <= 0.0) load_angle += 2.0 * kPi;
    set_points.push_back(load_angle);
  }
  return set_points;
}

RevolutionWorst WorstOverRevolution(const ScenarioConfig& config, double preferred_kick_rad_s,
                                    int jobs) {
  const std::vector<double> set_points = RevolutionSetPoints_rad(config);
  std::vector<RevolutionWorst> at(set_points.size());
  InParallel(set_points.size(), jobs, [&](std::size_t i) {
    at[i] = LargestCycleAt(AtSetPoint(config, set_points[i]), preferred_kick_rad_s);
  });
  RevolutionWorst worst = at.front();
  for (const RevolutionWorst& w : at)
    if (w.pp_deg > worst.pp_deg) worst = w;
  return worst;
}

std::vector<double> MapKicks_rad_s() {
  std::vector<double> kicks;
  for (double size : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
    kicks.push_back(DegToRad(size));
    kicks.push_back(-DegToRad(size));
  }
  return kicks;
}

std::optional<double> LargestCyclePp_rad(const ScenarioConfig& config,
                                         const HuntingSearch& search) {
  const HuntingPrediction p = PredictHuntingCycles(config, search);
  if (!p.available) return std::nullopt;
  const HuntingCycle* c = p.largest_attracting();
  return c ? c->pp_rad : 0.0;
}

std::vector<CycleMap> ComputeCycleMaps(const StudyOptions& o, const std::vector<StudyRow>& rows) {
  std::vector<CycleMap> maps;
  for (const std::string& name : ControllerNames(rows)) {
    const std::vector<const StudyRow*> mine = RowsOf(rows, name);
    if (!o.map_gain_scales.empty())
      maps.push_back(MapOf(o, mine, MapAxis::kGainScale, o.map_gain_scales));
    if (!o.map_restitutions.empty())
      maps.push_back(MapOf(o, mine, MapAxis::kRestitution, o.map_restitutions));
  }
  return maps;
}

std::vector<ToleranceAnswer> AnswerTolerance(const StudyOptions& o,
                                             const std::vector<StudyRow>& rows,
                                             double kick_time_s) {
  std::vector<ToleranceAnswer> answers;
  if (!o.max_cycle_deg) return answers;
  for (const std::string& name : ControllerNames(rows))
    answers.push_back(AnswerFor(o, RowsOf(rows, name), kick_time_s));
  return answers;
}

}  // namespace gearsim::sim
