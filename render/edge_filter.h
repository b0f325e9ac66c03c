#pragma once
// Anti-aliasing after the fact, on the CPU: on llvmpipe 4x MSAA costs 2.5x the frame time at
// 1280x720, and the same filter as a full-screen shader pass costs more still (its texture
// fetches), while this pass over the read-back bytes leaves alone every pixel off an edge.

#include <cstdint>
#include <vector>

#include "render/image.h"

namespace gearsim::render {

/// A pixel whose 4-neighbourhood spans a luma contrast above max(kMinContrast, kRelativeContrast x
/// its brightest) is on an edge. It is blended with its neighbour across the edge: by how far
/// it lies from the nearer end of the edge, found by walking along the seam between the two
/// rows (or columns) up to kEdgeSearch pixels each way, so that a long, nearly straight edge
/// becomes the ramp its pixels' coverage would give (0.5 at the end, 0 at the middle); and at
/// least by how much it stands out of its 3x3 neighbourhood (a lone pixel, a thin line).
/// Pixels off an edge, and the image's size, are unchanged. Luma is 0.299 R + 0.587 G + 0.114 B.
Image FilterEdges(const Image& image);

/// FilterEdges in place, keeping its buffers from frame to frame (a frame's worth of fresh
/// memory each time costs page faults).
class EdgeFilter {
 public:
  void Apply(Image& image);

 private:
  std::vector<std::uint8_t> luma_, source_;
};

inline constexpr float kMinContrast = 1.0f / 64.0f;
inline constexpr float kRelativeContrast = 1.0f / 16.0f;
inline constexpr int kEdgeSearch = 32;

}  // namespace gearsim::render
