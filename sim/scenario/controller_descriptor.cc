#include "sim/scenario/controller_descriptor.h"

#include <algorithm>

namespace gearsim::sim {

std::span<const ControllerDescriptor* const> AllControllerDescriptors() {
  static const ControllerDescriptor* const all[] = {&PidDescriptor(), &TransferFunctionDescriptor(),
                                                    &CascadeDescriptor(),
                                                    &StateFeedbackDescriptor()};
  return all;
}

controllers::CommandLimits ReadClampedRange(YamlMap& map, const ControllerContext& context) {
  const std::string aw = map.Choice("anti_windup", {"clamp", "none"}, "clamp");
  return {context.command_min, context.command_max,
          aw == "none" ? controllers::AntiWindup::kNone : controllers::AntiWindup::kClamp};
}

const ControllerDescriptor& DescriptorOf(const ControllerConfig& c) {
  const auto all = AllControllerDescriptors();
  return **std::find_if(all.begin(), all.end(),
                        [&](const ControllerDescriptor* d) { return d->kind() == c.kind; });
}

const ControllerDescriptor* ControllerDescriptorOfType(const std::string& type) {
  for (const ControllerDescriptor* d : AllControllerDescriptors()) {
    for (const char* name : d->types()) {
      if (type == name) return d;
    }
  }
  return nullptr;
}

}  // namespace gearsim::sim
