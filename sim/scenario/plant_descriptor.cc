#include "sim/scenario/plant_descriptor.h"

#include "sim/core/errors.h"

namespace gearsim::sim {

const PlantDescriptor& DescriptorOf(PlantKind plant) {
  switch (plant) {
    case PlantKind::kServo:
      return ServoDescriptor();
    case PlantKind::kMaglev:
      return MaglevDescriptor();
  }
  GEARSIM_DEMAND(false);
  return ServoDescriptor();
}

std::span<const PlantDescriptor* const> AllDescriptors() {
  static const PlantDescriptor* const all[] = {&ServoDescriptor(), &MaglevDescriptor()};
  return all;
}

}  // namespace gearsim::sim
