#include "models/plant.h"

namespace gearsim::models {

void StepPlant(Plant& plant, long step, double dt_s) {
  plant.PreStep(static_cast<double>(step) * dt_s, dt_s);
  plant.StepPhysics(dt_s);
  plant.PostStep(static_cast<double>(step + 1) * dt_s);
}

void HoldCommand(Plant& plant, std::span<const double> command, long first_step, int steps,
                 double dt_s) {
  plant.ApplyCommand(command);
  for (int s = 0; s < steps; ++s) StepPlant(plant, first_step + s, dt_s);
}

}  // namespace gearsim::models
