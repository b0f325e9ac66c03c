#pragma once
// One batch at a time per output folder: two batches writing one folder would both run every
// point and race on its summary.

#include <filesystem>

namespace gearsim::sim {

/// Holds an exclusive lock on DIR/.gearsim.lock for its lifetime (a POSIX record lock: the
/// kernel drops it when the process ends, however it ends, so a crash leaves no stale lock, and
/// forked workers do not inherit it). Throws ConfigError naming the folder and the holder's pid
/// when another process holds it.
class FolderLock {
 public:
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace gearsim::sim
