#pragma once
// Reading a scene's `controller:` section (see scenes/README.md for the keys).

#include "controllers/transfer_function.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/yaml_reader.h"

namespace gearsim::sim {

/// The command range is the amplifier's (in the loop's command units); `design_model` is the
/// nominal linear model in loop units that state-feedback gains are designed on.
ControllerConfig ReadController(YamlMap map, double command_min, double command_max,
                                const controllers::StateSpace& design_model,
                                double control_period_s);

}  // namespace gearsim::sim
