#include "sim/core/files.h"

#include <fmt/format.h>
#include <unistd.h>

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
  std::string text(max_bytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw InputFileError("cannot be read");
  if (text.size() > max_bytes) {
    throw InputFileError(
        fmt::format("is larger than the {} MiB that input files may have", max_bytes >> 20));
  }
  return text;
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path temporary = path.string() + fmt::format(".partial.{}", getpid());
  {
    std::ofstream out(temporary, std::ios::binary);
    out << content;
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  }
  std::filesystem::rename(temporary, path);
}

}  // namespace gearsim
