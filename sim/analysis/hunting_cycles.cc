#include "sim/analysis/hunting_cycles.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "sim/analysis/hunting_map.h"
#include "sim/analysis/rest_play.h"
#include "sim/core/units.h"
#include "sim/run/limit_cycle.h"

namespace gearsim::sim {
namespace {

constexpr double kRestShareOfPlay = 1e-6;  // a swing below this share of the play is rest
constexpr double kCandidateDistance = 1e-2;
constexpr double kRoundingDistance = 1e-9;
constexpr double kNewtonStart = 1e-4;  // a return this close starts Newton at once  // scaled
                                       // return distance worth a Newton start
constexpr int kObserveRounds = 4;      // windows watched before an outcome is called undecided
constexpr double kNewtonTolerance = 1e-12;
constexpr int kNewtonIterations = 12;
constexpr double kDifferenceStep = 1e-7;  // share of each coordinate's range along the orbit

using Vector = Eigen::VectorXd;

// A loop state as one vector [plant; controller]; the flank travels beside it.
Vector Flat(const LoopState& s) {
  Vector v(s.plant.size() + s.controller.size());
  v << s.plant, s.controller;
  return v;
}

LoopState Unflat(const Vector& v, long plant_size, int flank) {
  return {v.head(plant_size), v.tail(v.size() - plant_size), flank};
}

struct Orbit {
  std::vector<LoopState> states;  // one per control instant
  std::vector<int> impacts;
  bool saturated = false;
};

Orbit Iterate(const HuntingMap& map, LoopState s, long periods) {
  Orbit o;
  o.states.reserve(periods);
  o.impacts.reserve(periods);
  for (long k = 0; k < periods; ++k) {
    PeriodEvents ev;
    o.states.push_back(s);
    s = map.Step(s, &ev);
    o.impacts.push_back(ev.impacts);
    o.saturated = o.saturated || ev.saturated;
  }
  return o;
}

// The load angle's peak to peak over `periods` from s in continuous time.
double ContinuousPeakToPeak(const HuntingMap& map, LoopState s, long periods) {
  OutputRange range;
  for (long k = 0; k < periods; ++k) s = map.Step(s, nullptr, &range);
  return range.span();
}

LoopState StepN(const HuntingMap& map, LoopState s, int n) {
  for (int k = 0; k < n; ++k) s = map.Step(s);
  return s;
}

// Each coordinate's range over the orbit: the yardstick of distances and difference steps.
Vector Ranges(const std::vector<LoopState>& states) {
  Vector lo = Flat(states.front()), hi = lo;
  for (const LoopState& s : states) {
    const Vector v = Flat(s);
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vector range = hi - lo;
  return range.array().max(1e-12 * std::max(range.maxCoeff(), 1e-300));
}

// The period at which the second half of the window comes back nearest to itself: the smallest
// n within twice the best return's distance, or within kRoundingDistance (a multiple of the
// period returns as well, as near when both are at rounding), if that is below kCandidateDistance.
struct Candidate {
  int period = 0;  // control periods; 0: nothing returns within kCandidateDistance
  double distance = std::numeric_limits<double>::infinity();
};

Candidate CandidatePeriod(const std::vector<LoopState>& states, const Vector& scale) {
  const long w = static_cast<long>(states.size());
  Eigen::MatrixXd scaled(scale.size(), w);
  for (long k = 0; k < w; ++k) scaled.col(k) = Flat(states[k]).cwiseQuotient(scale);
  std::vector<double> worst(w / 2 + 1, 0.0);
  double best = kCandidateDistance;
  for (long n = 1; n <= w / 2; ++n) {
    for (long k = w / 2; k < w && worst[n] < 2.0 * best; ++k)
      worst[n] = std::max(worst[n], (scaled.col(k) - scaled.col(k - n)).cwiseAbs().maxCoeff());
    best = std::min(best, worst[n]);
  }
  for (long n = 1; n <= w / 2; ++n)
    if (worst[n] <= std::max(2.0 * best, kRoundingDistance) && worst[n] < kCandidateDistance)
      return {static_cast<int>(n), worst[n]};
  return {};
}

// Coordinates on which the n-period map is smooth at a base state: all of them in the play;
// on a flank, those that keep the contact (the two sides' common angle and speed, the current,
// the controller), since a state on a flank stays on it under a small change of these.
Eigen::MatrixXd Chart(const LoopState& base) {
  const long p = base.plant.size(), d = p + base.controller.size();
  if (base.flank == 0) return Eigen::MatrixXd::Identity(d, d);
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(d, d - 2);
  v(0, 0) = v(2, 0) = 1.0;  // theta_m and theta_l together
  v(1, 1) = v(3, 1) = 1.0;  // w_m and w_l together
  for (long i = 4; i < d; ++i) v(i, i - 2) = 1.0;
  return v;
}

struct FixedPoint {
  LoopState state;
  Eigen::MatrixXd jacobian;  // of the n-period map, in chart coordinates
  bool converged = false;
};

FixedPoint Refine(const HuntingMap& map, LoopState x, int n, const Vector& range) {
  const long p = x.plant.size();
  const Eigen::MatrixXd v = Chart(x);
  const Eigen::MatrixXd project = (v.transpose() * v).ldlt().solve(v.transpose());
  const Vector step = (project * range).cwiseAbs() * kDifferenceStep;
  const Vector chart_scale = (project * range).cwiseAbs();
  FixedPoint f;
  double previous = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < kNewtonIterations; ++iteration) {
    const Vector at = Flat(x);
    const LoopState image = StepN(map, x, n);
    const Vector residual = project * (Flat(image) - at);
    Eigen::MatrixXd jacobian(v.cols(), v.cols());
    for (long j = 0; j < v.cols(); ++j) {
      const Vector dx = v.col(j) * step(j);
      const Vector plus = Flat(StepN(map, Unflat(at + dx, p, x.flank), n));
      const Vector minus = Flat(StepN(map, Unflat(at - dx, p, x.flank), n));
      jacobian.col(j) = project * (plus - minus) / (2.0 * step(j));
    }
    f.jacobian = jacobian;
    f.state = x;
    const double size = (residual.array() / chart_scale.array()).abs().maxCoeff();
    if (size < kNewtonTolerance && image.flank == x.flank) {
      f.converged = true;
      return f;
    }
    if (!(size < previous)) return f;  // not converging: no fixed point here (or not smooth)
    previous = size;
    const Eigen::MatrixXd g = jacobian - Eigen::MatrixXd::Identity(v.cols(), v.cols());
    const Vector correction = g.partialPivLu().solve(-residual);
    x = Unflat(at + v * correction, p, x.flank);
  }
  return f;
}

double FirstHarmonic(const std::vector<double>& y) {
  const double n = static_cast<double>(y.size());
  std::complex<double> sum = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k)
    sum += y[k] * std::exp(std::complex<double>(0.0, -2.0 * kPi * static_cast<double>(k) / n));
  return 2.0 * std::abs(sum) / n;
}

HuntingCycle LockedCycle(const HuntingMap& map, const Orbit& window, int n) {
  const Vector range = Ranges(window.states);
  // Base the Newton iteration where the gap is freest: the map is smoothest there.
  const long w = static_cast<long>(window.states.size());
  long base = w - 1;
  for (long k = w - n; k < w; ++k) {
    const LoopState& s = window.states[k];
    const LoopState& b = window.states[base];
    if (s.flank == 0 &&
        (b.flank != 0 || std::abs(HuntingMap::Gap(s)) < std::abs(HuntingMap::Gap(b))))
      base = k;
  }
  const FixedPoint f = Refine(map, window.states[base], n, range);
  const Orbit orbit = Iterate(map, f.state, n);
  HuntingCycle c;
  c.locked = true;
  c.newton_converged = f.converged;
  c.state = f.state;
  c.period_control_steps = n;
  c.period_s = n * map.period_s();
  std::vector<double> y;
  int impacts = 0;
  for (int k = 0; k < n; ++k) {
    y.push_back(HuntingMap::Output(orbit.states[k]));
    impacts += orbit.impacts[k];
  }
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  c.pp_rad = *hi - *lo;
  c.pp_continuous_rad = ContinuousPeakToPeak(map, f.state, n);
  c.first_harmonic_rad = FirstHarmonic(y);
  c.impacts_per_period = impacts;
  c.saturates = orbit.saturated;
  const Eigen::VectorXcd mu = f.jacobian.eigenvalues();
  c.multipliers.assign(mu.data(), mu.data() + mu.size());
  std::sort(c.multipliers.begin(), c.multipliers.end(),
            [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  c.stable = !c.multipliers.empty() && std::abs(c.multipliers.front()) < 1.0;
  return c;
}

HuntingCycle UnlockedCycle(const HuntingMap& map, const Orbit& window) {
  std::vector<double> t, y;
  int impacts = 0;
  for (std::size_t k = 0; k < window.states.size(); ++k) {
    t.push_back(static_cast<double>(k) * map.period_s());
    y.push_back(HuntingMap::Output(window.states[k]));
    impacts += window.impacts[k];
  }
  const LimitCycle measured = DetectLimitCycle(t, y, 0.0, 0.0);
  HuntingCycle c;
  c.locked = false;
  c.period_s = measured.period_s;
  c.pp_rad = measured.peak_to_peak;
  c.pp_continuous_rad =
      ContinuousPeakToPeak(map, window.states.front(), static_cast<long>(window.states.size()));
  c.first_harmonic_rad = measured.first_harmonic;
  if (measured.found)
    c.impacts_per_period = impacts * measured.period_s / (t.back() + map.period_s());
  c.saturates = window.saturated;
  c.stable = true;  // reached by iterating the map: it attracts
  c.state = window.states.back();
  return c;
}

// Whether two cycles are one (or mirror images of each other, the loop being odd).
bool SameCycle(const HuntingCycle& a, const HuntingCycle& b) {
  if (a.locked != b.locked) return false;
  if (a.locked && a.period_control_steps != b.period_control_steps) return false;
  const auto close = [](double x, double y) {
    return std::abs(x - y) <= 1e-6 * std::abs(x) + 1e-300;
  };
  if (a.locked)
    return close(a.pp_rad, b.pp_rad) && close(a.first_harmonic_rad, b.first_harmonic_rad);
  // An invariant curve's envelope over a finite window is known to within its slow drift.
  return std::abs(a.pp_rad - b.pp_rad) <= 1e-2 * a.pp_rad &&
         std::abs(a.period_s - b.period_s) <= 5e-3 * a.period_s;
}

struct Destination {
  std::optional<HuntingCycle> cycle;  // none: at rest (or undecided)
  bool undecided = false;
  double late_pp_rad = 0.0;  // the load angle's peak to peak over the first window
};

// Where the loop goes from s, watched for up to kObserveRounds windows: rest when the load angle
// swings less than kRestShareOfPlay of the play, a locked cycle when Newton converges on an
// attracting fixed point of the n-period map, an invariant curve when the oscillation is
// sustained and regular but does not lock.
Destination Follow(const HuntingMap& map, LoopState s, long observe) {
  double last_distance = std::numeric_limits<double>::infinity();
  double late_pp = 0.0;
  for (int round = 0; round < kObserveRounds; ++round) {
    const Orbit window = Iterate(map, s, observe);
    s = map.Step(window.states.back());
    std::vector<double> t, y;
    for (std::size_t k = 0; k < window.states.size(); ++k) {
      t.push_back(static_cast<double>(k) * map.period_s());
      y.push_back(HuntingMap::Output(window.states[k]));
    }
    const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
    if (round == 0) late_pp = *hi - *lo;
    if (*hi - *lo <= kRestShareOfPlay * 2.0 * map.half_play_rad()) {
      return {std::nullopt, false, late_pp};
    }
    // Newton is tried on a return that is close, or that is closing in (a slowly attracting
    // locked cycle); a return that stays as far is an invariant curve's near-return.
    const Candidate c = CandidatePeriod(window.states, Ranges(window.states));
    const bool closing = c.distance < 0.5 * last_distance;
    last_distance = c.distance;
    if (c.period > 0 && (c.distance < kNewtonStart || closing)) {
      HuntingCycle cycle = LockedCycle(map, window, c.period);
      if (cycle.newton_converged && cycle.stable) return {cycle, false, late_pp};
    }
    if ((round > 0 && !closing) || c.period == 0) {
      if (DetectLimitCycle(t, y, 0.0, 0.0).found)
        return {UnlockedCycle(map, window), false, late_pp};
    }
  }
  return {std::nullopt, true, late_pp};
}

// The search's starts as (load kick, step) pairs: the kicks, then the steps.
std::vector<std::pair<double, double>> StartsOf(const HuntingSearch& search) {
  std::vector<std::pair<double, double>> starts;
  for (double kick : search.kicks_rad_s.empty() ? DefaultKicks_rad_s() : search.kicks_rad_s) {
    starts.emplace_back(kick, 0.0);
  }
  for (double size : search.steps_rad) starts.emplace_back(0.0, size);
  return starts;
}

int RestFlank(const ScenarioConfig& config, const HuntingSearch& search) {
  const double step = config.reference.step_size();
  return search.rest_flank.value_or(step > 0.0 ? 1 : (step < 0.0 ? -1 : 0));
}

// At rest on `flank`, the load kicked, the loop `step` short of its rest along the rigid chain
// (the motor and the load alike).
LoopState StartState(const HuntingMap& map, int flank, double kick_rad_s, double step_rad) {
  LoopState s = map.Rest(flank);
  s.plant(3) += kick_rad_s;
  s.plant(0) -= step_rad;
  s.plant(2) -= step_rad;
  return s;
}

}  // namespace

double HuntingSwing_deg(const ScenarioConfig& config, const HuntingSearch& search) {
  const HuntingMap map(config);
  const long settle = std::lround(search.settle_s / map.period_s());
  const long observe = std::lround(search.observe_s / map.period_s());
  const int rest_flank = RestFlank(config, search);
  double swing = 0.0;
  for (const auto& [kick, size] : StartsOf(search)) {
    LoopState s = StepN(map, StartState(map, rest_flank, kick, size), static_cast<int>(settle));
    double low = HuntingMap::Output(s), high = low;
    for (long k = 0; k < observe; ++k) {
      s = map.Step(s);
      low = std::min(low, HuntingMap::Output(s));
      high = std::max(high, HuntingMap::Output(s));
    }
    swing = std::max(swing, high - low);
  }
  return RadToDeg(swing);
}

std::vector<double> DefaultKicks_rad_s() {
  std::vector<double> kicks;
  for (int i = -3; i <= 9; ++i) {
    const double size = DegToRad(std::pow(10.0, i / 3.0));
    kicks.push_back(size);
    kicks.push_back(-size);
  }
  return kicks;
}

const HuntingCycle* HuntingPrediction::largest_attracting() const {
  const HuntingCycle* best = nullptr;
  for (const HuntingCycle& c : cycles)
    if (c.stable && (!best || c.pp_rad > best->pp_rad)) best = &c;
  return best;
}

double HuntingPrediction::hunting_pp_deg() const {
  const HuntingCycle* c = largest_attracting();
  double pp = c ? c->pp_rad : 0.0;
  for (const KickOutcome& k : kicks) pp = std::max(pp, k.late_pp_rad);
  return RadToDeg(pp);
}

HuntingPrediction PredictHuntingCycles(const ScenarioConfig& config, const HuntingSearch& search) {
  HuntingPrediction p;
  p.note = HuntingMapUnavailable(config);
  if (!p.note.empty()) return p;
  const HuntingMap map(config);
  p.available = true;
  const long settle = std::lround(search.settle_s / map.period_s());
  const long observe = std::lround(search.observe_s / map.period_s());
  const std::vector<double> kicks =
      search.kicks_rad_s.empty() ? DefaultKicks_rad_s() : search.kicks_rad_s;
  const int rest_flank = RestFlank(config, search);
  for (const auto& [kick, size] : StartsOf(search)) {
    const LoopState s = StartState(map, rest_flank, kick, size);
    const Destination d = Follow(map, StepN(map, s, static_cast<int>(settle)), observe);
    KickOutcome outcome{kick, size, d.undecided ? KickOutcome::kUndecided : KickOutcome::kRest,
                        d.late_pp_rad};
    if (d.cycle) {
      const auto known = std::find_if(p.cycles.begin(), p.cycles.end(), [&](const HuntingCycle& k) {
        return SameCycle(k, *d.cycle);
      });
      outcome.cycle = static_cast<int>(known - p.cycles.begin());
      if (known == p.cycles.end()) p.cycles.push_back(*d.cycle);
    }
    p.kicks.push_back(outcome);
  }
  p.note = fmt::format(
      "exact one-period map (closed-form modes, events, impacts with e = {}), {} load kicks{} from "
      "rest ({}), each iterated {} s then watched {} s; locked cycles refined by Newton on the "
      "n-period map{}",
      map.restitution(), kicks.size(),
      search.steps_rad.empty() ? std::string()
                               : fmt::format(" and {} step{}", search.steps_rad.size(),
                                             search.steps_rad.size() == 1 ? "" : "s"),
      rest_flank == 0 ? "gap centred"
                      : (rest_flank > 0 ? "on the +b/2 flank" : "on the -b/2 flank"),
      search.settle_s, search.observe_s, RestPlayText(RestPlayOf(config)));
  return p;
}

nlohmann::json ToJson(const HuntingPrediction& p) {
  nlohmann::json j = {{"available", p.available}, {"formulation", p.note}};
  j["hunting_cycles"] = nlohmann::json::array();
  for (const HuntingCycle& c : p.cycles) {
    nlohmann::json mu = nlohmann::json::array();
    for (const auto& m : c.multipliers) mu.push_back({m.real(), m.imag()});
    j["hunting_cycles"].push_back({{"locked", c.locked},
                                   {"period_s", c.period_s},
                                   {"period_control_steps", c.period_control_steps},
                                   {"pp_deg", RadToDeg(c.pp_rad)},
                                   {"pp_continuous_deg", RadToDeg(c.pp_continuous_rad)},
                                   {"first_harmonic_deg", RadToDeg(c.first_harmonic_rad)},
                                   {"impacts_per_period", c.impacts_per_period},
                                   {"multipliers", mu},
                                   {"stable", c.stable},
                                   {"saturates", c.saturates},
                                   {"newton_converged", c.newton_converged}});
  }
  j["kick_scan"] = nlohmann::json::array();
  for (const KickOutcome& k : p.kicks) {
    nlohmann::json entry = {
        {"kick_deg_s", RadToDeg(k.kick_rad_s)},
        {"ends", k.cycle == KickOutcome::kRest        ? nlohmann::json("rest")
                 : k.cycle == KickOutcome::kUndecided ? nlohmann::json("undecided")
                                                      : nlohmann::json(k.cycle)},
        {"late_pp_deg", RadToDeg(k.late_pp_rad)}};
    if (k.step_rad != 0.0) entry["step_deg"] = RadToDeg(k.step_rad);
    j["kick_scan"].push_back(entry);
  }
  return j;
}

}  // namespace gearsim::sim
