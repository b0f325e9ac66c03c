#pragma once
// What this binary is: its version and how it was built (for result files and batch manifests).

#include <string>

namespace gearsim {

const char* Version();

struct BuildInfo {
  std::string build_type;  // CMAKE_BUILD_TYPE
  std::string compiler;    // id and version
  std::string cxx_flags;   // the flags of that build type
  std::string sanitize;    // GEARSIM_SANITIZE, empty when none
};
BuildInfo ThisBuild();

}  // namespace gearsim
