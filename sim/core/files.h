#pragma once
// Writing result files so that a reader never sees half of one.

#include <filesystem>
#include <string>

namespace gearsim {

/// Writes `content` to `path` through a temporary name in the same folder (the writer's pid in
/// it, so shards of a batch sharing a folder never collide), then renames it into place. Throws
/// std::runtime_error when the file cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

}  // namespace gearsim
