#include "sim/run/picture_module.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;

std::string ModuleName(GlBackend gl) {
  return gl == GlBackend::kEgl ? "libgearsim_pictures_egl.so" : "libgearsim_pictures.so";
}

std::vector<fs::path> Candidates(const std::string& name) {
  std::vector<fs::path> paths;
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    paths.push_back(exe.parent_path() / name);
    // Installed: PREFIX/bin/gearsim and PREFIX/<libdir>/gearsim/libgearsim_pictures*.so.
    paths.push_back(exe.parent_path() / GEARSIM_PICTURES_FROM_BIN / name);
  }
  const fs::path built = fs::path(GEARSIM_PICTURES_DIR) / name;
  if (std::find(paths.begin(), paths.end(), built) == paths.end()) paths.push_back(built);
  return paths;
}

// Each module opened once and never closed: OSMesa, EGL and LLVM keep state for the process's
// life.
MakePictureBackend Factory(GlBackend gl) {
  static std::mutex mutex;
  static std::map<GlBackend, MakePictureBackend> factories;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto found = factories.find(gl); found != factories.end()) return found->second;
  std::string problems;
  for (const fs::path& path : Candidates(ModuleName(gl))) {
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) {
      const char* why = dlerror();
      problems += fmt::format("\n  {}: {}", path.string(), why ? why : "not loaded");
      continue;
    }
    const auto factory = reinterpret_cast<MakePictureBackend>(dlsym(module, kMakePictureBackend));
    if (factory) return factories[gl] = factory;
    problems += fmt::format("\n  {}: no {}", path.string(), kMakePictureBackend);
  }
  throw std::runtime_error(
      fmt::format("cannot open the picture module for gl {} (renderer and video), tried:{}",
                  kGlBackendNames[static_cast<int>(gl)], problems));
}

}  // namespace

std::unique_ptr<PictureBackend> OpenPictureBackend(const PictureRequest& request) {
  return std::unique_ptr<PictureBackend>(Factory(request.gl)(request));
}

}  // namespace gearsim::sim
