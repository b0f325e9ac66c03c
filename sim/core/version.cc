#include "sim/core/version.h"

namespace gearsim {

const char* Version() { return GEARSIM_VERSION; }

BuildInfo ThisBuild() {
  return {GEARSIM_BUILD_TYPE, GEARSIM_COMPILER, GEARSIM_CXX_FLAGS, GEARSIM_SANITIZERS};
}

}  // namespace gearsim
