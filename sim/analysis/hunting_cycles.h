#pragma once
// Hunting cycles of the servo loop with play, from the exact one-period map (hunting_map.h):
// a kick scan from the rest state finds where each load kick ends (at rest or on a cycle); a
// cycle that locks to the control period is a fixed point of the n-period map, refined by
// Newton's method with its multipliers (the eigenvalues of the map's Jacobian along the orbit);
// one that does not lock lies on an invariant curve, and is described by iterating the map
// (mean period, envelope), not forced to a fixed point. docs/model.md, section 4b.

#include <complex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/analysis/hunting_map.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

struct HuntingCycle {
  bool locked = false;
  int period_control_steps = 0;  // locked: n; not locked: 0
  double period_s = 0.0;         // locked: n T; not locked: mean time between upward mean crossings
  double pp_rad = 0.0;           // the load angle at the control instants (as sampled): max - min
  /// The load angle over the continuous time between them (the closed form's turning points):
  /// what a fine-step simulation shows, at least pp_rad.
  double pp_continuous_rad = 0.0;
  double first_harmonic_rad = 0.0;                // amplitude of its component at 1 / period_s
  double impacts_per_period = 0.0;                // flank arrivals per period (both flanks)
  std::vector<std::complex<double>> multipliers;  // locked: largest modulus first
  bool stable = false;                            // all multipliers inside the unit circle
  /// The command reaches its limits on it: exact for a PID (the map runs its anti-windup), not
  /// for state feedback (whose anti-windup the map does not model).
  bool saturates = false;
  bool newton_converged = false;  // locked: the fixed point was refined to rounding
  LoopState state;  // a state on it at a control instant (locked: the refined fixed point)
};

/// Where one start from rest ends: a load kick, or a step (the rest displaced along the rigid
/// chain).
struct KickOutcome {
  static constexpr int kRest = -1, kUndecided = -2;
  double kick_rad_s = 0.0;  // the load's speed change, as plant.load_kick gives it
  double step_rad = 0.0;    // a step start: the step's size (the loop starts that far short)
  int cycle = kRest;        // index into cycles, kRest, or kUndecided (still changing at the end)
  /// The load angle's peak to peak over the first window watched after settling, at the control
  /// instants: what a run's late window then shows, a long transient's included.
  double late_pp_rad = 0.0;
};

struct HuntingPrediction {
  bool available = false;
  std::string note;  // why there is none, or how it was found
  std::vector<HuntingCycle> cycles;
  std::vector<KickOutcome> kicks;

  /// The attracting cycle of largest peak-to-peak, or nullptr.
  const HuntingCycle* largest_attracting() const;
  /// What the hunting spec judges (docs/model.md section 5): the largest of that cycle's peak to
  /// peak and every start's late_pp_rad, deg (0 when every start comes to rest by then).
  double hunting_pp_deg() const;
};

struct HuntingSearch {
  /// Load kicks from rest, rad/s; empty: +- log-spaced 0.1 .. 1000 deg/s, three per decade.
  std::vector<double> kicks_rad_s;
  /// Steps from rest, rad at the load: starts with the whole loop that far short of its rest (the
  /// plant moved along the rigid chain, the controller at rest), after the kicks.
  std::vector<double> steps_rad;
  /// The rest the kicks start from: the gap on this flank (+-1) or centred (0); unset: the flank
  /// the reference step ends on (+1 for a rise, -1 for a fall: the motor side pushes the load
  /// there).
  std::optional<int> rest_flank;
  double settle_s = 5.0;   // iterated before the outcome is judged
  double observe_s = 3.0;  // then watched (up to four times, while undecided)
};

std::vector<double> DefaultKicks_rad_s();

HuntingPrediction PredictHuntingCycles(const ScenarioConfig& config,
                                       const HuntingSearch& search = {});

/// The hunting value alone, without finding the cycles (what `design tune` evaluates for every
/// candidate): the largest peak to peak of the load angle, at the control instants, over
/// observe_s after settle_s from each of the search's starts, deg. The scene must have a map.
double HuntingSwing_deg(const ScenarioConfig& config, const HuntingSearch& search);

/// {available, formulation, hunting_cycles: [{locked, period_s, period_control_steps, pp_deg,
/// pp_continuous_deg, first_harmonic_deg, impacts_per_period, multipliers: [[re, im]...], stable,
/// saturates}], kick_scan: [{kick_deg_s, ends}]}.
nlohmann::json ToJson(const HuntingPrediction& prediction);

}  // namespace gearsim::sim
