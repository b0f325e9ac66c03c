#pragma once
// The motor-load mesh's play where the loop comes to rest. Wheels with runout have a play that
// changes along the revolution (sim/core/gear_errors.h); the predictions of a backlash cycle (the
// describing function and the exact map) model one play, the one at the set point: the load rests
// there, and a hunting cycle of a degree moves it along the revolution too little for the play to
// change (docs/model.md, "Manufacturing errors").

#include <string>

#include "models/servo/gear_train_params.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

struct RestPlay {
  double play_rad = 0.0;
  /// From the wheels' errors at the set point (a teeth mesh with runout); else the mesh's one play.
  bool along_revolution = false;
  double set_point_rad = 0.0;  // the load angle it is taken at
};

/// The set point the loop rests at: the reference's last step (a sine's offset).
double SetPointOf(const Reference& reference);

/// A mesh's play at the set point of a servo scene (the motor-load mesh's, which the predictions
/// model, by default). Throws std::invalid_argument where the teeth would jam there.
RestPlay RestPlayOf(const ScenarioConfig& config, models::Mesh mesh = models::Mesh::kMotorLoad);

/// For a prediction's note: ", b = ... deg, the play at the set point ... deg (the wheels'
/// errors)", or nothing when the mesh has one play.
std::string RestPlayText(const RestPlay& rest);

}  // namespace gearsim::sim
