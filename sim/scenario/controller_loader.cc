#include "sim/scenario/controller_loader.h"

#include <vector>

#include "sim/scenario/controller_descriptor.h"

namespace gearsim::sim {

ControllerConfig ReadController(YamlMap map, double command_min, double command_max,
                                const controllers::StateSpace& design_model,
                                double control_period_s) {
  std::vector<std::string> types;
  for (const ControllerDescriptor* d : AllControllerDescriptors()) {
    for (const char* type : d->types()) types.emplace_back(type);
  }
  const std::string type = map.Choice("type", types, std::nullopt);
  ControllerConfig c;
  ControllerDescriptorOfType(type)->Read(
      map, type, {command_min, command_max, design_model, control_period_s}, c);
  map.Finish();
  return c;
}

}  // namespace gearsim::sim
