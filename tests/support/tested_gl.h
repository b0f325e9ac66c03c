#pragma once
// The OpenGL back end a render test binary draws with: render_test is linked with OSMesa and
// render_test_egl with EGL (tests/CMakeLists.txt sets GEARSIM_TEST_GL to kOsMesa or kEgl), and
// the exports they run open the picture module of the same back end.

#include "sim/core/pictures.h"

namespace gearsim {

inline constexpr GlBackend kTestedGl = GlBackend::GEARSIM_TEST_GL;

}  // namespace gearsim
