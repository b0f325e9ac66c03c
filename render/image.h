#pragma once
// An 8-bit RGB image, top row first, and its PNG form (libpng).

#include <cstdint>
#include <filesystem>
#include <vector>

namespace gearsim::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3

  bool operator==(const Image&) const = default;
};

/// Writes `path` through a temporary name. Throws std::runtime_error naming the file.
void WritePng(const std::filesystem::path& path, const Image& image);
/// Reads an 8-bit RGB or RGBA PNG (alpha dropped). Throws std::runtime_error naming the file.
Image ReadPng(const std::filesystem::path& path);

}  // namespace gearsim::render
