#pragma once
// `gearsim design tune`: a controller structure's parameters searched until the scene's specs
// hold on the loop as it runs, with a stated distance of the sampled loop from -1; when no
// controller of the structure meets them all, which specs bind and the trade-off between them.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/analysis/hunting_cycles.h"
#include "sim/design/tunable_controller.h"
#include "sim/run/metrics.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

struct TuneRequest {
  /// TunableController's text; "" keeps the scene's; "auto": StructureLadder's structures in
  /// turn, the first whose tuned controller meets every spec (or the richest, explained).
  std::string structure;
  double min_distance = 0.5;  // least min |1 + L(e^jwT)|: gain margin >= 6 dB, phase >= 29 deg
  int searches = 8;           // local searches: from the scene's controller, then the scan's best
  int scan_points = 512;      // low-discrepancy points scanned for the starts
  int evaluations_per_search = 600;
  std::uint64_t seed = 1;     // shifts the scan (the same seed, the same controller)
  double span_decades = 2.0;  // gains searched within this of the scene's
  /// Once every spec can be met with `headroom` to spare (each value <= limit / headroom), the
  /// controller among those with the least control energy (the sampled run's integral of u^2);
  /// false: the controller with the most common headroom.
  bool least_energy = true;
  double headroom = 1.25;
  bool explain = true;            // when the specs cannot all be met: binding specs, trade-off
  int front_points = 7;           // trade-off points per relaxed spec
  double front_relaxation = 3.0;  // the relaxed spec's limit goes from 1x to this x its bound
};

/// One quantity the search holds: a spec of metrics.specs (an upper limit), the distance from
/// -1 (a lower limit), or the control energy (not a limit: what the second phase minimizes).
/// Measured on the loop as it runs (RunSampledLoop for the step, the sampled loop's frequency
/// response for the bands and the distance).
struct TuneTarget {
  std::string name;  // the spec's key, "distance_from_-1" or "control_energy_V2_s"
  double value = 0.0;
  double limit = 0.0;
  bool lower_limit = false;
  std::optional<double> at_Hz;  // where a band's worst gain, or the closest approach, lies
  bool judged = true;           // false for the control energy
  bool met() const { return !judged || (lower_limit ? value >= limit : value <= limit); }
};

struct LoopEvaluation {
  bool stable = false;
  double spectral_radius = 0.0;  // largest |z| of the sampled closed loop
  Metrics metrics;               // the sampled run's (not judged)
  /// The specs in JudgeSpecs' order, then the distance, then the control energy.
  std::vector<TuneTarget> targets;
  /// ln(value / limit) per target (ln(limit / value) for the distance), floored: <= 0 is met.
  std::vector<double> excess;
};

struct TunedPoint {
  std::vector<double> values;  // one magnitude per TunableController parameter
  LoopEvaluation evaluation;
  bool met = false;  // every target met
};

/// A spec that no controller of the structure meets while the others hold: `best` is the best
/// value it reaches with every other spec and the distance held.
struct BindingSpec {
  std::string name;
  double limit = 0.0;
  std::optional<double> best;       // empty when the others could not be held either
  std::optional<TunedPoint> point;  // the controller that reaches `best`
};

/// One point of a trade-off: `relaxed`'s limit raised to relaxed_limit, the binding spec's best
/// value with the other specs and the distance held.
struct FrontPoint {
  std::string relaxed, binding;
  double relaxed_limit = 0.0, binding_value = 0.0, binding_limit = 0.0;
  bool others_held = false;
  std::vector<double> values;
};

struct TuneProgress {
  std::string phase;  // "tune", "without overshoot_pct", "trade-off ..."
  int search = 0, searches = 0;
  long evaluations = 0;
  double search_worst = 0.0, best_worst = 0.0;  // the largest excess the phase minimizes
  bool best_met = false;                        // the best so far holds every limit of the phase
};

/// One rung of `--structure auto`'s ladder, as it was tuned.
struct TriedStructure {
  std::string text;         // "" (the scene's) or "cascade:Z1/P1,Z2/P2"
  std::string description;  // TunableController's
  bool met = false;
  std::vector<std::string> missed;  // the targets its best controller misses
};

struct TuneOutcome {
  TunableController structure;
  LoopEvaluation scene;  // the scene's own controller
  TunedPoint start;      // where the searches begin: the scene's, with any added corners
  /// The tuned controller: when every spec can be met, the one the objective picks; when not,
  /// the one that meets all but a binding spec and brings that one closest to its limit (the
  /// first phase's compromise when no single spec binds).
  TunedPoint best;
  std::vector<std::string> not_tuned;  // specs the loop cannot judge, with the reason
  std::vector<BindingSpec> binding;    // filled when best.met is false
  std::vector<std::vector<std::string>> binding_pairs;  // when no single spec binds
  std::vector<FrontPoint> front;
  long evaluations = 0;                // with `auto`: over every structure tried
  std::vector<TriedStructure> ladder;  // `auto` only: every structure tried, in order
};

/// The search: a Halton scan of the parameters' log box (shifted by the seed) ranks start points;
/// NLopt's COBYLA minimizes t subject to ln(value / limit) <= t for every spec and the distance
/// held (an epigraph: the controller that meets every spec with the largest common factor to
/// spare, or misses the worst by the least). With least_energy, a second phase from there
/// minimizes ln(control energy) subject to every spec's excess <= max(t, -ln headroom) and the
/// distance. Each search reports through `progress`.
/// Throws ConfigError for a request the tuner cannot take (located at "TuneRequest", keyed by
/// the field; the CLI names its flag instead) or a scene it cannot tune.
TuneOutcome Tune(const ScenarioConfig& base, const TuneRequest& request,
                 const std::function<void(const TuneProgress&)>& progress);

/// The exact map's search a candidate's hunting spec is judged by (HuntingSwing_deg; docs/model.md
/// section 5a): load kicks of +-20 deg/s from rest (the backlash study's) and the scene's step,
/// each iterated 2 s and watched 1 s (`analyze`: 26 kicks and the step over 8 s).
HuntingSearch TunerHuntingSearch(const ScenarioConfig& config);

/// The targets of one controller (exposed for tests and the report).
LoopEvaluation EvaluateLoop(const ScenarioConfig& config, const TuneRequest& request);
/// The scene's attenuation specs no loop evaluation can judge (no band, no tone), each with why.
std::vector<std::string> SpecsTheLoopCannotJudge(const ScenarioConfig& config);

}  // namespace gearsim::sim
