#include "sim/design/tuner.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "sim/core/errors.h"

namespace gearsim::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A request field out of its range: the error names the field (the CLI names its flag instead).
void Demand(bool ok, const std::string& field, const std::string& problem) {
  if (!ok) throw ConfigError("TuneRequest", field, problem);
}

// What a search minimizes: the largest excess over `soft` (the epigraph's t), subject to each
// `hard` target's excess staying at most its allowance.
struct Problem {
  std::vector<int> soft;
  std::vector<std::pair<int, double>> hard;
};

struct Score {
  double hard = 0.0;   // the largest hard excess beyond its allowance, 0 when all hold
  double worst = 0.0;  // the largest soft excess
};

Score ScoreOf(const std::vector<double>& excess, const Problem& p) {
  Score s{0.0, -kInf};
  for (int i : p.soft) s.worst = std::max(s.worst, excess[i]);
  for (const auto& [i, allowed] : p.hard) s.hard = std::max(s.hard, excess[i] - allowed);
  if (p.soft.empty()) s.worst = -1e3;
  return s;
}

bool Better(const Score& a, const Score& b) {
  constexpr double kTolerance = 1e-9;
  if (a.hard > kTolerance || b.hard > kTolerance) return a.hard < b.hard;
  return a.worst < b.worst;
}

// The parameters on log10 of their magnitudes, evaluated with the last point cached (COBYLA asks
// for the objective and the constraints of one point separately).
class Evaluator {
 public:
  Evaluator(const TunableController& structure, const TuneRequest& request)
      : structure_(structure), request_(request) {
    for (const TunedParameter& p : structure.parameters()) {
      low_.push_back(std::log10(p.low));
      high_.push_back(std::log10(p.high));
    }
  }
  int dimension() const { return static_cast<int>(low_.size()); }
  const std::vector<double>& low() const { return low_; }
  const std::vector<double>& high() const { return high_; }
  long evaluations() const { return evaluations_; }

  std::vector<double> Magnitudes(const double* x) const {
    std::vector<double> values(low_.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i] = std::pow(10.0, std::clamp(x[i], low_[i], high_[i]));
    }
    return values;
  }

  const TunedPoint& At(const double* x) {
    const std::vector<double> values = Magnitudes(x);
    if (!has_last_ || values != last_.values) {
      last_.values = values;
      last_.evaluation = EvaluateLoop(structure_.Apply(values), request_);
      last_.met = std::all_of(last_.evaluation.targets.begin(), last_.evaluation.targets.end(),
                              [](const TuneTarget& t) { return t.met(); });
      has_last_ = true;
      ++evaluations_;
    }
    return last_;
  }

 private:
  const TunableController& structure_;
  const TuneRequest& request_;
  std::vector<double> low_, high_;
  TunedPoint last_;
  bool has_last_ = false;
  long evaluations_ = 0;
};

std::vector<double> LogOf(const std::vector<double>& values) {
  std::vector<double> x;
  for (double v : values) x.push_back(std::log10(v));
  return x;
}

// One COBYLA search of `p` from x0 (log10 magnitudes); the best point it evaluated.
struct Found {
  TunedPoint point;
  Score score;
};

struct SearchContext {
  Evaluator* evaluator;
  const Problem* problem;
  Found* best;
  bool any = false;
};

double Objective(unsigned n, const double* x, double*, void*) { return x[n - 1]; }

void Constraints(unsigned m, double* result, unsigned n, const double* x, double*, void* data) {
  auto* c = static_cast<SearchContext*>(data);
  const TunedPoint& point = c->evaluator->At(x);
  const std::vector<double>& excess = point.evaluation.excess;
  unsigned k = 0;
  for (int i : c->problem->soft) result[k++] = excess[i] - x[n - 1];
  for (const auto& [i, allowed] : c->problem->hard) result[k++] = excess[i] - allowed;
  GEARSIM_DEMAND(k == m);
  const Score score = ScoreOf(excess, *c->problem);
  if (!c->any || Better(score, c->best->score)) {
    c->best->point = point;
    c->best->score = score;
    c->any = true;
  }
}

Found Search(Evaluator& evaluator, const Problem& problem, const std::vector<double>& x0,
             int evaluations) {
  const int n = evaluator.dimension();
  Found best;
  SearchContext context{&evaluator, &problem, &best};
  const TunedPoint& first = evaluator.At(x0.data());
  best.point = first;
  best.score = ScoreOf(first.evaluation.excess, problem);
  context.any = true;
  if (problem.soft.empty() && problem.hard.empty()) return best;

  nlopt::opt opt(nlopt::LN_COBYLA, n + 1);
  std::vector<double> low = evaluator.low(), high = evaluator.high();
  low.push_back(-1e3);
  high.push_back(1e3);
  opt.set_lower_bounds(low);
  opt.set_upper_bounds(high);
  opt.set_min_objective(Objective, nullptr);
  const std::size_t constraints = problem.soft.size() + problem.hard.size();
  opt.add_inequality_mconstraint(Constraints, &context, std::vector<double>(constraints, 0.0));
  opt.set_maxeval(evaluations);
  opt.set_xtol_abs(1e-7);
  std::vector<double> step(n, 0.25);
  step.push_back(0.5);
  opt.set_initial_step(step);
  std::vector<double> x = x0;
  x.push_back(std::max(best.score.worst, -50.0) + 0.05);
  if (problem.soft.empty()) x.back() = 0.0;
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // A round-off stop or a failed step: the best point evaluated so far stands.
  }
  return best;
}

// Halton's sequence (bases the first primes), each coordinate shifted by a number drawn from
// the seed (a Cranley-Patterson rotation): point i in [0, 1)^d.
class Scan {
 public:
  Scan(int dimension, std::uint64_t seed) {
    static const int kPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37,
                                  41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89};
    Demand(dimension <= static_cast<int>(std::size(kPrimes)), "structure",
           fmt::format("at most {} parameters, got {}", std::size(kPrimes), dimension));
    std::uint64_t state = seed;
    for (int d = 0; d < dimension; ++d) {
      bases_.push_back(kPrimes[d]);
      // SplitMix64: a fixed, portable stream from the seed.
      std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
      z ^= z >> 31;
      shifts_.push_back(static_cast<double>(z >> 11) * 0x1.0p-53);
    }
  }
  std::vector<double> Point(std::uint64_t index) const {
    std::vector<double> u;
    for (std::size_t d = 0; d < bases_.size(); ++d) {
      double f = 1.0, r = 0.0;
      for (std::uint64_t i = index + 1; i > 0; i /= bases_[d]) {
        f /= bases_[d];
        r += f * static_cast<double>(i % bases_[d]);
      }
      r += shifts_[d];
      u.push_back(r - std::floor(r));
    }
    return u;
  }

 private:
  std::vector<int> bases_;
  std::vector<double> shifts_;
};

struct ScanPoint {
  std::vector<double> x;
  std::vector<double> excess;
};

// The `count` scan points that score best on `p`, in order.
std::vector<std::vector<double>> BestStarts(const std::vector<ScanPoint>& scan, const Problem& p,
                                            int count) {
  std::vector<int> order(scan.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return Better(ScoreOf(scan[a].excess, p), ScoreOf(scan[b].excess, p));
  });
  std::vector<std::vector<double>> starts;
  for (int i = 0; i < count && i < static_cast<int>(order.size()); ++i) {
    starts.push_back(scan[order[i]].x);
  }
  return starts;
}

}  // namespace

namespace {

void CheckTuneRequest(const TuneRequest& request) {
  Demand(request.min_distance > 0.0 && request.min_distance < 1.0, "min_distance",
         fmt::format("in (0, 1), got {}", request.min_distance));
  Demand(request.searches >= 1 && request.searches <= 1000, "searches", "in [1, 1000]");
  Demand(request.scan_points >= 0 && request.scan_points <= 1000000, "scan_points", "in [0, 1e6]");
  Demand(request.evaluations_per_search >= 10 && request.evaluations_per_search <= 1000000,
         "evaluations_per_search", "in [10, 1e6]");
  Demand(request.front_points >= 2 && request.front_points <= 100, "front_points", "in [2, 100]");
  Demand(request.headroom >= 1.0 && request.headroom <= 100.0, "headroom", "in [1, 100]");
  Demand(request.front_relaxation > 1.0 && request.front_relaxation <= 100.0, "front_relaxation",
         "in (1, 100]");
}

std::vector<ScanPoint> HaltonScan(Evaluator& evaluator, const TuneRequest& request) {
  std::vector<ScanPoint> scan;
  const Scan halton(evaluator.dimension(), request.seed);
  for (int i = 0; i < request.scan_points; ++i) {
    const std::vector<double> u = halton.Point(static_cast<std::uint64_t>(i));
    std::vector<double> x(u.size());
    for (std::size_t d = 0; d < u.size(); ++d) {
      x[d] = evaluator.low()[d] + u[d] * (evaluator.high()[d] - evaluator.low()[d]);
    }
    scan.push_back({x, evaluator.At(x.data()).evaluation.excess});
  }
  return scan;
}

// Searches of one phase, from the starts given and from the scan's best for the problem; the
// best found, each search said to `progress`.
class Searches {
 public:
  Searches(Evaluator& evaluator, const std::vector<ScanPoint>& scan, int specs,
           const std::function<void(const TuneProgress&)>& progress)
      : evaluator_(evaluator), scan_(scan), specs_(specs), progress_(progress) {}

  Found operator()(const std::string& phase, const Problem& p,
                   std::vector<std::vector<double>> starts, int count, int evaluations) {
    for (std::vector<double>& s : BestStarts(scan_, p, count)) starts.push_back(std::move(s));
    starts.resize(std::min<std::size_t>(starts.size(), count));
    // A search is a function of its start: the same start twice would only repeat its work.
    for (std::size_t k = 1; k < starts.size();) {
      if (std::find(starts.begin(), starts.begin() + k, starts[k]) != starts.begin() + k) {
        starts.erase(starts.begin() + k);
      } else {
        ++k;
      }
    }
    Found best;
    bool any = false;
    // The energy has no limit: with it minimized, holding means the hard limits hold.
    const bool energy = std::find(p.soft.begin(), p.soft.end(), specs_ + 1) != p.soft.end();
    for (std::size_t k = 0; k < starts.size(); ++k) {
      const Found found = Search(evaluator_, p, starts[k], evaluations);
      if (!any || Better(found.score, best.score)) best = found, any = true;
      if (progress_) {
        progress_({phase, static_cast<int>(k) + 1, static_cast<int>(starts.size()),
                   evaluator_.evaluations(), found.score.worst, best.score.worst,
                   best.score.hard <= 1e-9 && (energy || best.score.worst <= 0.0)});
      }
    }
    return best;
  }

 private:
  Evaluator& evaluator_;
  const std::vector<ScanPoint>& scan_;
  int specs_;
  const std::function<void(const TuneProgress&)>& progress_;
};

// What a failed tuning explains: which specs bind (without which the rest are met, the distance
// always held), each one's best with the others at their limits, and the trade-off as each
// other spec's limit is relaxed.
class Explanation {
 public:
  Explanation(Searches& search, const TuneRequest& request, int specs, const Problem& all,
              const Found& tuned, TuneOutcome& out)
      : search_(search),
        request_(request),
        specs_(specs),
        all_(all),
        tuned_(tuned),
        out_(out),
        targets_(out.start.evaluation.targets),
        without_(specs) {}

  void FindBindingSpecs() {
    const int few = std::max(2, request_.searches / 3);
    for (int i = 0; i < specs_; ++i) {
      Problem p;
      for (int j = 0; j < specs_; ++j) {
        if (j != i) p.soft.push_back(j);
      }
      p.hard = all_.hard;
      without_[i] = search_("without " + targets_[i].name, p, {LogOf(out_.best.values)}, few,
                            request_.evaluations_per_search);
      if (without_[i].score.hard > 1e-9 || without_[i].score.worst > 0.0) continue;
      // Its best with every other spec held at its limit, searched from where the others are
      // met and from phase 1's compromise: a point that never settles (or never rises) is on a
      // plateau of its time spec, which a search from there cannot leave.
      Problem alone{{i}, {{specs_, 0.0}}};
      for (int j : p.soft) alone.hard.push_back({j, 0.0});
      const Found f = search_("best " + targets_[i].name, alone,
                              {LogOf(without_[i].point.values), LogOf(tuned_.point.values)}, 2,
                              request_.evaluations_per_search);
      BindingSpec b{targets_[i].name, targets_[i].limit, std::nullopt, std::nullopt};
      if (f.score.hard <= 1e-9) {
        b.best = f.point.evaluation.targets[i].value;
        b.point = f.point;
      }
      out_.binding.push_back(b);
    }
    // Meeting all but one spec beats missing every one a little: the binding spec that comes
    // closest to its limit gives the tuned controller.
    const BindingSpec* closest = nullptr;
    for (const BindingSpec& b : out_.binding) {
      if (b.point && (!closest || *b.best / b.limit < *closest->best / closest->limit)) {
        closest = &b;
      }
    }
    if (closest) out_.best = *closest->point;
  }

  // With no single spec binding, the pairs without which the rest are met.
  void FindBindingPairs() {
    for (int i = 0; i < specs_; ++i) {
      for (int j = i + 1; j < specs_; ++j) {
        Problem p;
        for (int k = 0; k < specs_; ++k) {
          if (k != i && k != j) p.soft.push_back(k);
        }
        p.hard = all_.hard;
        const Found f = search_("without " + targets_[i].name + " and " + targets_[j].name, p,
                                {LogOf(without_[i].point.values), LogOf(without_[j].point.values)},
                                2, request_.evaluations_per_search);
        if (f.score.hard <= 1e-9 && f.score.worst <= 0.0) {
          out_.binding_pairs.push_back({targets_[i].name, targets_[j].name});
        }
      }
    }
  }

  // Each binding spec's best value as each other spec's limit is relaxed.
  void TraceTradeOff() {
    for (const BindingSpec& b : out_.binding) {
      const int bi =
          static_cast<int>(std::find_if(targets_.begin(), targets_.end(),
                                        [&](const TuneTarget& t) { return t.name == b.name; }) -
                           targets_.begin());
      for (int a = 0; a < specs_; ++a) {
        if (a != bi) TraceFront(b, bi, a);
      }
    }
  }

 private:
  void TraceFront(const BindingSpec& b, int bi, int a) {
    // From the binding spec's best (every other spec held), else from where they are met.
    std::vector<double> x = LogOf(b.point ? b.point->values : without_[bi].point.values);
    for (int k = 0; k < request_.front_points; ++k) {
      const double factor = std::pow(request_.front_relaxation, k / (request_.front_points - 1.0));
      Problem p{{bi}, {{specs_, 0.0}}};
      for (int j = 0; j < specs_; ++j) {
        if (j != bi) p.hard.push_back({j, j == a ? std::log(factor) : 0.0});
      }
      const Found f =
          search_(fmt::format("trade-off {} vs {} x{:.3g}", b.name, targets_[a].name, factor), p,
                  {x}, 1, request_.evaluations_per_search);
      x = LogOf(f.point.values);
      out_.front.push_back({targets_[a].name, b.name, targets_[a].limit * factor,
                            f.point.evaluation.targets[bi].value, b.limit, f.score.hard <= 1e-9,
                            f.point.values});
    }
  }

  Searches& search_;
  const TuneRequest& request_;
  int specs_;
  const Problem& all_;
  const Found& tuned_;
  TuneOutcome& out_;
  const std::vector<TuneTarget> targets_;
  std::vector<Found> without_;
};

}  // namespace

namespace {

TuneOutcome TuneStructure(const ScenarioConfig& base, const TuneRequest& request,
                          const std::function<void(const TuneProgress&)>& progress) {
  TuneOutcome out{TunableController(base, request.structure, request.span_decades),
                  EvaluateLoop(base, request),
                  {},
                  {},
                  SpecsTheLoopCannotJudge(base),
                  {},
                  {},
                  {},
                  0,
                  {}};
  Evaluator evaluator(out.structure, request);
  const std::vector<double> x_start = LogOf(out.structure.start());
  out.start = evaluator.At(x_start.data());
  const std::vector<TuneTarget>& targets = out.start.evaluation.targets;
  const int specs = static_cast<int>(targets.size()) - 2;  // then the distance, the energy
  Demand(specs > 0, "scene",
         "the scene sets no spec the tuner can judge (metrics.specs: settling_time_s, "
         "overshoot_pct, rise_time_s, steady_state_error, or an attenuation with its band)");
  Problem all;
  for (int i = 0; i < specs; ++i) all.soft.push_back(i);
  all.hard = {{specs, 0.0}};
  const std::vector<ScanPoint> scan = HaltonScan(evaluator, request);
  Searches search(evaluator, scan, specs, progress);

  const Found tuned =
      search("tune", all, {x_start}, request.searches, request.evaluations_per_search);
  out.best = tuned.point;
  if (out.best.met && request.least_energy) {
    // Among the controllers that keep every spec at least as far inside as the headroom asks
    // (or as far as the first phase got), the one with the least control energy.
    Problem gentle{{specs + 1}, {{specs, 0.0}}};
    const double allowed = std::max(tuned.score.worst, -std::log(request.headroom));
    for (int i = 0; i < specs; ++i) gentle.hard.push_back({i, allowed});
    const Found least =
        search("least energy", gentle, {LogOf(out.best.values)}, 2, request.evaluations_per_search);
    if (least.score.hard <= 1e-9) out.best = least.point;
  }
  if (!out.best.met && request.explain) {
    Explanation explain(search, request, specs, all, tuned, out);
    explain.FindBindingSpecs();
    if (out.binding.empty()) explain.FindBindingPairs();
    explain.TraceTradeOff();
  }
  out.evaluations = evaluator.evaluations();
  return out;
}

}  // namespace

TuneOutcome Tune(const ScenarioConfig& base, const TuneRequest& request,
                 const std::function<void(const TuneProgress&)>& progress) {
  CheckTuneRequest(request);
  if (request.structure != "auto") return TuneStructure(base, request, progress);
  const std::vector<std::string> ladder = StructureLadder(base, request.span_decades);
  std::vector<TriedStructure> tried;
  long evaluations = 0;
  for (std::size_t i = 0; i < ladder.size(); ++i) {
    TuneRequest rung = request;
    rung.structure = ladder[i];
    const bool last = i + 1 == ladder.size();
    rung.explain = request.explain && last;  // only the richest says what binds
    const std::string label = ladder[i].empty() ? "the scene's" : ladder[i];
    auto labelled = [&](const TuneProgress& p) {
      TuneProgress q = p;
      q.phase = label + ": " + p.phase;
      if (progress) progress(q);
    };
    TuneOutcome o = TuneStructure(base, rung, labelled);
    evaluations += o.evaluations;
    TriedStructure t{ladder[i], o.structure.description(), o.best.met, {}};
    for (const TuneTarget& target : o.best.evaluation.targets) {
      if (!target.met()) t.missed.push_back(target.name);
    }
    tried.push_back(t);
    if (o.best.met || last) {
      o.ladder = tried;
      o.evaluations = evaluations;
      return o;
    }
  }
  throw InternalError("the structure ladder is never empty");
}

}  // namespace gearsim::sim
