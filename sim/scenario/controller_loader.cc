#include "sim/scenario/controller_loader.h"

#include <vector>

namespace gearsim::sim {

ControllerConfig ReadController(YamlMap map, const ControllerContext& context) {
  std::vector<std::string> types;
  for (const ControllerDescriptor* d : AllControllerDescriptors()) {
    for (const char* type : d->types()) types.emplace_back(type);
  }
  const std::string type = map.Choice("type", types, std::nullopt);
  ControllerConfig c;
  ControllerDescriptorOfType(type)->Read(map, type, context, c);
  map.Finish();
  return c;
}

}  // namespace gearsim::sim
