#include "sim/run/picture_module.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModuleName = "libgearsim_pictures.so";

std::vector<fs::path> Candidates() {
  std::vector<fs::path> paths;
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    paths.push_back(exe.parent_path() / kModuleName);
    // Installed: PREFIX/bin/gearsim and PREFIX/<libdir>/gearsim/libgearsim_pictures.so.
    paths.push_back(exe.parent_path() / GEARSIM_PICTURES_FROM_BIN / kModuleName);
  }
  const fs::path built = GEARSIM_PICTURES_MODULE;
  if (std::find(paths.begin(), paths.end(), built) == paths.end()) paths.push_back(built);
  return paths;
}

// Opened once and never closed: OSMesa and LLVM keep state for the process's life.
MakePictureBackend Factory() {
  static std::once_flag once;
  static MakePictureBackend factory = nullptr;
  static std::string problems;
  std::call_once(once, [] {
    for (const fs::path& path : Candidates()) {
      void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!module) {
        const char* why = dlerror();
        problems += fmt::format("\n  {}: {}", path.string(), why ? why : "not loaded");
        continue;
      }
      factory = reinterpret_cast<MakePictureBackend>(dlsym(module, kMakePictureBackend));
      if (factory) return;
      problems += fmt::format("\n  {}: no {}", path.string(), kMakePictureBackend);
    }
  });
  if (!factory) {
    throw std::runtime_error("cannot open the picture module (renderer and video), tried:" +
                             problems);
  }
  return factory;
}

}  // namespace

std::unique_ptr<PictureBackend> OpenPictureBackend(const PictureRequest& request) {
  return std::unique_ptr<PictureBackend>(Factory()(request));
}

}  // namespace gearsim::sim
