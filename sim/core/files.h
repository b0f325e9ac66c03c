#pragma once
// Reading input files safely and writing result files so that a reader never sees half of one.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace gearsim {

/// Scenario and sweep files are read only when they are regular files of at most this size: a
/// FIFO or a device (/dev/zero) would be read forever, and no scenario needs a fraction of it.
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{4} << 20;  // 4 MiB

/// Why an input file was not read; what() is a phrase for the caller's message: "cannot be
/// opened", "is not a regular file (a FIFO, a device or a folder)", "is larger than 4 MiB ...".
class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole text of `path`, a regular file of at most max_bytes (read no further than that, so a
/// file that grows while read cannot run it over). Throws InputFileError otherwise.
std::string ReadInputFile(const std::filesystem::path& path,
                          std::uintmax_t max_bytes = kMaxInputFileBytes);

/// Writes `content` to `path` through a temporary name in the same folder (the writer's pid in
/// it, so shards of a batch sharing a folder never collide), flushes it to disk (fsync), then
/// renames it into place: after a crash or a full disk the file is whole or absent. Throws
/// std::runtime_error "cannot write PATH: <reason>" and leaves no temporary behind otherwise.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

}  // namespace gearsim
