#pragma once
// Draws a Snapshot off-screen: lit, depth-tested, back-face-culled meshes with MSAA, then the
// HUD (FreeType text and a strip chart of r and y), read back as an RGB image.

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "render/image.h"
#include "sim/core/snapshot.h"

namespace gearsim::render {

struct RenderOptions {
  int width = 640;
  int height = 480;
  int samples = 4;  // MSAA samples (clamped to what the context offers)
  bool hud = true;
  std::string font = "";  // empty: kDefaultFont
  /// KeepLargeAllocationsOnTheHeap (sim/core/memory.h): llvmpipe's large per-frame buffers would
  /// otherwise be fresh mmaps whose page faults halve the frame rate. Off only to measure that.
  bool malloc_fix = true;
};

class Renderer {
 public:
  /// Creates its own off-screen context. Throws std::runtime_error when OpenGL or the font is not
  /// available.
  explicit Renderer(const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  Image Draw(const Snapshot& snapshot, const Camera& camera);
  /// The context's description (version, renderer), for reports.
  std::string Description() const;
  int samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gearsim::render
