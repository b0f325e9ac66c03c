#pragma once
// The checks the command line's options go through: every path to write, and every number (a
// finite value in a closed or open range, so that inf, nan and 1e300 are refused with the option
// named, as a scene key's out-of-range value is).

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <string>

#include "sim/core/text.h"

namespace gearsim::cli {

/// A file or folder to write: an empty name would write into the current folder, and a name
/// that is not valid UTF-8 text would reach result files.
inline const CLI::Validator kOutputPath(
    [](std::string& path) -> std::string {
      if (path.empty()) return "must not be empty: give a file or folder name";
      if (const auto bad = FirstBadTextByte(path)) return BadByteProblem(path, *bad);
      return "";
    },
    "PATH");

/// A number in [low, high] (or with an open end: `low_open`, `high_open`), finite. Checked on the
/// text, before CLI11 converts it; an integer option's text that is not an integer is still
/// refused by the conversion.
inline CLI::Validator Within(double low, double high, bool low_open = false,
                             bool high_open = false) {
  const std::string range =
      fmt::format("{}{}, {}{}", low_open ? "(" : "[", low, high, high_open ? ")" : "]");
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool parsed = !text.empty() && end == text.c_str() + text.size();
        const bool inside =
            (low_open ? value > low : value >= low) && (high_open ? value < high : value <= high);
        if (parsed && std::isfinite(value) && inside) return "";
        return fmt::format("expected a finite number in {}, got '{}'", range, text);
      },
      "in " + range);
}

}  // namespace gearsim::cli
