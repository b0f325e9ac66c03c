#pragma once
// The HUD's font: printable ASCII rasterized once by FreeType into one coverage texture.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gearsim::render {

/// Where Debian's fonts-dejavu-core puts its monospaced face.
inline constexpr const char* kDefaultFont = "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf";

struct Glyph {
  int x = 0, y = 0, width = 0, height = 0;  // in the atlas
  int left = 0, top = 0;                    // bearing from the pen position (top: up)
  int advance = 0;                          // pixels
};

class GlyphAtlas {
 public:
  /// Throws std::runtime_error naming the font file if FreeType cannot load it.
  GlyphAtlas(const std::string& font_path, int pixel_height);

  /// The glyph of a printable ASCII character ('?' for others).
  const Glyph& Get(char c) const;
  int width() const { return width_; }
  int height() const { return height_; }
  int line_height() const { return line_height_; }
  const std::vector<std::uint8_t>& coverage() const { return coverage_; }

 private:
  std::array<Glyph, 95> glyphs_{};
  int width_ = 0, height_ = 0, line_height_ = 0;
  std::vector<std::uint8_t> coverage_;
};

}  // namespace gearsim::render
