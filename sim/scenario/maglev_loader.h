#pragma once
// Reading a maglev scene's `plant:` section: the parameters with the per-student offsets, the
// driver, the gap sensor's noise and the initial state.

#include "models/maglev_ball.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/yaml_reader.h"

namespace gearsim::sim {

models::MaglevParams ReadMaglev(YamlMap plant, const TimeConfig& time);

}  // namespace gearsim::sim
