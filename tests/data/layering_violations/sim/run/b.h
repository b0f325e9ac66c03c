#pragma once
// Includes the core, but sim/run/CMakeLists.txt does not link it.
#include "sim/core/a.h"
