gearsim_add_library(gearsim_core
  SOURCES errors.cc files.cc gear_errors.cc gear_geometry.cc gear_mechanics.cc hash.cc memory.cc text.cc version.cc
  DEPS fmt::fmt)

# How this binary was built, for result files and batch manifests (sim/core/version.h).
string(TOUPPER "${CMAKE_BUILD_TYPE}" GEARSIM_BUILD_TYPE_UPPER)
set_source_files_properties(version.cc PROPERTIES COMPILE_DEFINITIONS
  "GEARSIM_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";GEARSIM_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";GEARSIM_CXX_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${GEARSIM_BUILD_TYPE_UPPER}}\";GEARSIM_SANITIZERS=\"${GEARSIM_SANITIZE}\"")

# Also linked into the picture module (render/CMakeLists.txt), a shared object.
set_target_properties(gearsim_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
