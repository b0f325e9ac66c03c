#include "sim/analysis/rest_play.h"

#include <fmt/format.h>

#include "models/servo/gear_train_params.h"
#include "sim/core/units.h"

namespace gearsim::sim {

double SetPointOf(const Reference& reference) {
  if (reference.kind == Reference::Kind::kSine) return reference.offset;
  return reference.At(reference.step_time_s());
}

RestPlay RestPlayOf(const ScenarioConfig& config, models::Mesh mesh) {
  const models::GearTrainParams& train = config.servo().train;
  RestPlay rest;
  rest.play_rad = train.mesh(mesh).backlash_rad;
  rest.set_point_rad = SetPointOf(config.reference);
  if (const auto at = models::PlayAtLoadAngleOf(train, mesh, rest.set_point_rad)) {
    rest.play_rad = at->play_rad;
    rest.along_revolution = true;
  }
  return rest;
}

std::string RestPlayText(const RestPlay& rest) {
  if (!rest.along_revolution) return "";
  return fmt::format("; b = {:.6g} deg, the play at the set point {:.6g} deg (the wheels' errors)",
                     RadToDeg(rest.play_rad), RadToDeg(rest.set_point_rad));
}

}  // namespace gearsim::sim
