#pragma once
// Reading a scene's `controller:` section (see scenes/README.md for the keys).

#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/yaml_reader.h"

namespace gearsim::sim {

/// The section of the kind its `type` names, read against what the plant gives it.
ControllerConfig ReadController(YamlMap map, const ControllerContext& context);

}  // namespace gearsim::sim
