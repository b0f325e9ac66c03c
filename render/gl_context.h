#pragma once
// An off-screen OpenGL context. OSMesa (Mesa's llvmpipe on the CPU) today; the interface is all
// the renderer needs, so an EGL-surfaceless back end can replace it (Mesa dropped OSMesa after
// 25.0) without touching the drawing code.

#include <memory>
#include <string>

namespace gearsim::render {

class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Makes the context current on this thread (GL calls go to it afterwards).
  virtual void MakeCurrent() = 0;
  /// "OSMesa 22.3.6, OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)".
  virtual std::string Description() const = 0;
};

/// A core-profile 3.3+ context. Throws std::runtime_error if none can be made.
std::unique_ptr<GlContext> CreateOffscreenContext();

}  // namespace gearsim::render
