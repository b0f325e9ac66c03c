#pragma once
// Opens the picture module (libgearsim_pictures.so: renderer, PNG, video) on the first run that
// draws, so that a run without pictures starts without OSMesa, LLVM and libav.

#include <memory>

#include "sim/core/pictures.h"

namespace gearsim::sim {

/// The module next to the running executable, else where `cmake --install` puts it beside an
/// installed executable (PREFIX/<libdir>/gearsim/), else the one this build made (for programs
/// that live elsewhere in the build tree, such as the tests). Throws std::runtime_error naming
/// every path tried and why it failed.
std::unique_ptr<PictureBackend> OpenPictureBackend(const PictureRequest& request);

}  // namespace gearsim::sim
