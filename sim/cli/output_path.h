#pragma once
// The check every option naming a file or folder to write goes through.

#include <CLI/CLI.hpp>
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

}  // namespace gearsim::cli
