#include "sim/batch/folder_lock.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "sim/core/errors.h"

namespace gearsim::sim {

FolderLock::FolderLock(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / ".gearsim.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error(
        fmt::format("cannot open {}: {}", file.string(), std::strerror(errno)));
  }
  struct flock lock = {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;  // l_start = l_len = 0: the whole file
  if (::fcntl(fd_, F_SETLK, &lock) == 0) return;
  const int error = errno;
  struct flock holder = {};
  holder.l_type = F_WRLCK;
  holder.l_whence = SEEK_SET;
  const bool known = ::fcntl(fd_, F_GETLK, &holder) == 0 && holder.l_type != F_UNLCK;
  ::close(fd_);
  if (error != EACCES && error != EAGAIN) {
    throw std::runtime_error(
        fmt::format("cannot lock {}: {}", file.string(), std::strerror(error)));
  }
  throw ConfigError(dir.string(), "--out",
                    fmt::format("another gearsim batch{} is writing into this folder; wait for it "
                                "to end or give another --out",
                                known ? fmt::format(" (pid {})", holder.l_pid) : ""));
}

FolderLock::~FolderLock() { ::close(fd_); }

}  // namespace gearsim::sim
