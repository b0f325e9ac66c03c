#pragma once
// The describing-function prediction of hunting (a backlash limit cycle) in the servo loop.
//
// Formulation: the play of the motor-load mesh as a dead zone of half-width b/2 between two
// inertias, transmitting k (x -+ b/2) in contact, x = theta_m - theta_l at the load axis (the
// classic hysteresis-backlash DF would assume an inertia-free load, but here the load coasts
// inside the gap). The linear part seen by the dead zone is x / tau, the mesh torque tau acting
// +tau on the load and -tau on the motor side, with the rest of the loop closed around it as it
// runs: the sensor sampled every T, the controller as discretized, C(e^(jwT)), and the command
// held, whose fundamental at w is (1 - e^(-jwT)) / (jwT) times the sample's (the aliases are
// dropped, the DF's own filter hypothesis):
//   L_x(jw) = G_xtau + G_xu D G_ytau / (1 - G_yu D),   D = C(e^(jwT)) (1 - e^(-jwT)) / (jwT).
// A cycle is where 1 = N(A) L_x(jw): L_x real and positive. The dead-zone law is rigid (k -> oo):
// the gap then swings just past the play, A -> b/2, and the load angle's first harmonic is
// |G_ytau / (1 - G_yu D)| (b/2) / L_x. The elastic law uses its stiffness.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"

namespace gearsim::sim {

struct PredictedCycle {
  double frequency_Hz = 0.0;
  double output_amplitude_rad = 0.0;  // first harmonic of the load angle
  double gap_amplitude_rad = 0.0;     // of x = theta_m - theta_l, just over half the play
  bool stable = false;                // Loeb: attracting
};

struct BacklashPrediction {
  bool available = false;
  std::string note;                    // why there is none, or the formulation used
  std::vector<PredictedCycle> cycles;  // empty: no intersection
};

/// For a servo scene with play in the motor-load mesh only, and a PID or state-feedback
/// controller with a measured output; otherwise unavailable, with the reason.
BacklashPrediction PredictBacklashCycle(const ScenarioConfig& config);

/// {available, formulation, cycles: [{frequency_Hz, output_amplitude_deg, gap_amplitude_deg,
/// stable}]}, as `analyze --json` and the backlash study show it.
nlohmann::json ToJson(const BacklashPrediction& prediction);

}  // namespace gearsim::sim
