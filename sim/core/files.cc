#include "sim/core/files.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace gearsim {

std::string ReadInputFile(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) throw InputFileError("cannot be opened");
  if (!std::filesystem::is_regular_file(status)) {
    throw InputFileError("is not a regular file (a FIFO, a device or a folder)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputFileError("cannot be opened");
  // In chunks, up to one byte past the limit: a buffer of the limit's size would be cleared in
  // full for a scene of a few hundred bytes (4 M instructions of a 1 ms run's start-up).
  std::string text;
  std::array<char, 1 << 16> chunk;
  while (in && text.size() <= max_bytes) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputFileError("cannot be read");
  if (text.size() > max_bytes) {
    throw InputFileError(
        fmt::format("is larger than the {} MiB that input files may have", max_bytes >> 20));
  }
  return text;
}

namespace {

// "cannot write PATH: No space left on device", with errno as the failing call left it.
[[noreturn]] void FailWrite(const std::filesystem::path& path, int error) {
  throw std::runtime_error(fmt::format("cannot write {}: {}", path.string(), std::strerror(error)));
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path temporary = path.string() + fmt::format(".partial.{}", getpid());
  // POSIX calls, each checked: a stream's buffered write can fail only at close, unseen, and a
  // file renamed into place before its blocks are on disk is a finished-looking empty file after
  // a crash. So: write all, fsync, close, and only then rename.
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) FailWrite(path, errno);
  const char* data = content.data();
  std::size_t left = content.size();
  int error = 0;
  while (left > 0 && error == 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) {
      error = written < 0 ? errno : EIO;
    } else {
      data += written;
      left -= static_cast<std::size_t>(written);
    }
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && std::rename(temporary.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    FailWrite(path, error);
  }
}

}  // namespace gearsim
