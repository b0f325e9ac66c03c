#include "render/edge_filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <thread>
#include <vector>

namespace gearsim::render {
namespace {

// Luma per pixel in 1/255 steps, read with coordinates clamped to the image.
class LumaPlane {
 public:
  LumaPlane(const Image& image, std::vector<std::uint8_t>& storage)
      : width_(image.width), height_(image.height), luma_(storage) {
    luma_.resize(static_cast<std::size_t>(width_) * height_);
    for (std::size_t i = 0; i < luma_.size(); ++i) {
      const std::uint8_t* p = &image.rgb[3 * i];
      // 0.299, 0.587, 0.114 in 1/256ths (77 + 150 + 29 = 256), rounded.
      luma_[i] = static_cast<std::uint8_t>((77 * p[0] + 150 * p[1] + 29 * p[2] + 128) >> 8);
    }
  }
  float operator()(int x, int y) const {
    x = std::clamp(x, 0, width_ - 1);
    y = std::clamp(y, 0, height_ - 1);
    return luma_[static_cast<std::size_t>(y) * width_ + x] * (1.0f / 255.0f);
  }
  // Which pixels of row y may be on an edge (Blend's first test, in whole luma steps), for every
  // pixel at once in a loop the compiler vectorizes; the outermost rows and columns all may.
  void MayBeOnEdge(int y, std::vector<std::uint8_t>& flags) const {
    flags.assign(static_cast<std::size_t>(width_), 1);
    if (y == 0 || y == height_ - 1 || width_ < 3) return;
    const std::uint8_t* m = &luma_[static_cast<std::size_t>(y) * width_];
    const std::uint8_t *n = m - width_, *s = m + width_;
    for (int x = 1; x < width_ - 1; ++x) {
      const int highest =
          std::max(std::max(std::max(m[x], n[x]), std::max(s[x], m[x + 1])), m[x - 1]);
      const int lowest =
          std::min(std::min(std::min(m[x], n[x]), std::min(s[x], m[x + 1])), m[x - 1]);
      const int contrast = highest - lowest;
      // contrast / 255 >= kMinContrast (1/64) and >= kRelativeContrast (1/16) x highest / 255
      flags[static_cast<std::size_t>(x)] = (64 * contrast >= 255) & (16 * contrast >= highest);
    }
  }

 private:
  int width_, height_;
  std::vector<std::uint8_t>& luma_;
};

// The walk along an edge: short steps first, where most edges of a frame end.
constexpr std::array<int, 13> kStride = {1, 1, 1, 1, 1, 2, 2, 2, 2, 4, 4, 4, 8};
static_assert([] {
  int sum = 0;
  for (int s : kStride) sum += s;
  return sum;
}() >= kEdgeSearch);

// How far pixel (x, y) is to be blended towards (x + nx, y + ny), its neighbour across the edge.
float Blend(const LumaPlane& luma, int x, int y, int* nx, int* ny) {
  const float m = luma(x, y);
  const float n = luma(x, y - 1), s = luma(x, y + 1), e = luma(x + 1, y), w = luma(x - 1, y);
  const float lowest = std::min({m, n, s, e, w}), highest = std::max({m, n, s, e, w});
  const float contrast = highest - lowest;
  if (contrast < std::max(kMinContrast, kRelativeContrast * highest)) return 0.0f;
  const float ne = luma(x + 1, y - 1), nw = luma(x - 1, y - 1);
  const float se = luma(x + 1, y + 1), sw = luma(x - 1, y + 1);
  const float neighbourhood = (2.0f * (n + s + e + w) + ne + nw + se + sw) / 12.0f;
  float isolated = std::clamp(std::abs(neighbourhood - m) / contrast, 0.0f, 1.0f);
  isolated = isolated * isolated * (3.0f - 2.0f * isolated);  // smoothstep
  isolated = 0.75f * isolated * isolated;
  // A horizontal edge changes most from row to row.
  const float across_rows = 2.0f * std::abs(n + s - 2.0f * m) + std::abs(ne + se - 2.0f * e) +
                            std::abs(nw + sw - 2.0f * w);
  const float across_columns = 2.0f * std::abs(e + w - 2.0f * m) + std::abs(ne + nw - 2.0f * n) +
                               std::abs(se + sw - 2.0f * s);
  const bool horizontal = across_rows >= across_columns;
  float opposite = horizontal ? n : e;
  *nx = horizontal ? 0 : 1;
  *ny = horizontal ? -1 : 0;
  const float other = horizontal ? s : w;
  if (std::abs(other - m) > std::abs(opposite - m)) {
    opposite = other;
    *nx = -*nx;
    *ny = -*ny;
  }
  // The seam between the pixel's row and its neighbour's, walked both ways to where it changes.
  const int ax = horizontal ? 1 : 0, ay = horizontal ? 0 : 1;
  const float seam_luma = 0.5f * (m + opposite);
  const float threshold = 0.25f * std::abs(opposite - m);
  auto seam = [&](int k) {
    const int px = x + k * ax, py = y + k * ay;
    return 0.5f * (luma(px, py) + luma(px + *nx, py + *ny)) - seam_luma;
  };
  int forward = 0, backward = 0;
  float ahead = 0.0f, behind = 0.0f;
  bool forward_end = false, backward_end = false;
  for (int stride : kStride) {
    if (forward_end && backward_end) break;
    if (!forward_end) {
      forward += stride;
      ahead = seam(forward);
      forward_end = std::abs(ahead) >= threshold;
    }
    if (!backward_end) {
      backward += stride;
      behind = seam(-backward);
      backward_end = std::abs(behind) >= threshold;
    }
  }
  const float nearest = static_cast<float>(std::min(forward, backward));
  const float end = forward < backward ? ahead : behind;
  // Only the side of the seam that the edge's end turns away from is blended.
  const bool blends = (end < 0.0f) != (m < seam_luma);
  const float along_edge = blends ? 0.5f - nearest / static_cast<float>(forward + backward) : 0.0f;
  return std::max(along_edge, isolated);
}

}  // namespace

namespace {

void FilterRows(const std::vector<std::uint8_t>& source, const LumaPlane& luma, int first, int last,
                Image& image) {
  std::vector<std::uint8_t> candidates;
  for (int y = first; y < last; ++y) {
    luma.MayBeOnEdge(y, candidates);
    for (int x = 0; x < image.width; ++x) {
      if (!candidates[static_cast<std::size_t>(x)]) continue;
      int nx = 0, ny = 0;
      const float b = Blend(luma, x, y, &nx, &ny);
      if (b <= 0.0f) continue;
      const int ox = std::clamp(x + nx, 0, image.width - 1);
      const int oy = std::clamp(y + ny, 0, image.height - 1);
      const std::uint8_t* here = &source[(static_cast<std::size_t>(y) * image.width + x) * 3];
      const std::uint8_t* across = &source[(static_cast<std::size_t>(oy) * image.width + ox) * 3];
      std::uint8_t* target = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
      for (int c = 0; c < 3; ++c) {
        const float v = (1.0f - b) * here[c] + b * across[c];
        target[c] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 255.0f)));
      }
    }
  }
}

}  // namespace

void EdgeFilter::Apply(Image& image) {
  const LumaPlane luma(image, luma_);
  source_ = image.rgb;
  // Two halves at once (every pixel depends only on the source): the frame waits for this pass,
  // and llvmpipe's threads are idle meanwhile.
  const int middle = image.height / 2;
  std::thread top([&] { FilterRows(source_, luma, 0, middle, image); });
  FilterRows(source_, luma, middle, image.height, image);
  top.join();
}

Image FilterEdges(const Image& image) {
  Image out = image;
  EdgeFilter().Apply(out);
  return out;
}

}  // namespace gearsim::render
