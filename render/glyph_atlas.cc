#include "render/glyph_atlas.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <stdexcept>

namespace gearsim::render {

GlyphAtlas::GlyphAtlas(const std::string& font_path, int pixel_height) {
  FT_Library library = nullptr;
  if (FT_Init_FreeType(&library)) throw std::runtime_error("FreeType: cannot initialize");
  FT_Face face = nullptr;
  if (FT_New_Face(library, font_path.c_str(), 0, &face)) {
    FT_Done_FreeType(library);
    throw std::runtime_error(font_path +
                             ": FreeType cannot load this font (install "
                             "fonts-dejavu-core)");
  }
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixel_height));
  line_height_ = static_cast<int>(face->size->metrics.height >> 6);
  // One row of cells, each as large as the largest glyph box.
  const int cell = 2 * pixel_height;
  width_ = cell * static_cast<int>(glyphs_.size());
  height_ = cell;
  coverage_.assign(static_cast<std::size_t>(width_) * height_, 0);
  for (int i = 0; i < static_cast<int>(glyphs_.size()); ++i) {
    if (FT_Load_Char(face, static_cast<FT_ULong>(32 + i), FT_LOAD_RENDER)) continue;
    const FT_GlyphSlot slot = face->glyph;
    Glyph& g = glyphs_[i];
    g.x = i * cell;
    g.y = 0;
    g.width = std::min(static_cast<int>(slot->bitmap.width), cell);
    g.height = std::min(static_cast<int>(slot->bitmap.rows), cell);
    g.left = slot->bitmap_left;
    g.top = slot->bitmap_top;
    g.advance = static_cast<int>(slot->advance.x >> 6);
    for (int row = 0; row < g.height; ++row) {
      for (int col = 0; col < g.width; ++col) {
        coverage_[static_cast<std::size_t>(row) * width_ + g.x + col] =
            slot->bitmap.buffer[row * slot->bitmap.pitch + col];
      }
    }
  }
  FT_Done_Face(face);
  FT_Done_FreeType(library);
}

const Glyph& GlyphAtlas::Get(char c) const {
  const int i = c >= 32 && c <= 126 ? c - 32 : '?' - 32;
  return glyphs_[i];
}

}  // namespace gearsim::render
