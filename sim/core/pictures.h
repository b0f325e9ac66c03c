#pragma once
// What a run with pictures asks of the renderer, across the edge of the picture module: the
// renderer, the PNG writer and the video encoder (OSMesa, LLVM, libav) live in
// libgearsim_pictures.so, which a run opens only when it draws (sim/run/picture_module.h), so a
// run without pictures neither loads nor pays for them.

#include <filesystem>
#include <optional>
#include <string>

#include "sim/core/snapshot.h"

namespace gearsim {

struct VideoSettings {
  int width = 1280, height = 720;  // even, as yuv420p needs
  int fps = 30;
  int crf = 23;                     // libx264 constant rate factor, 0..51 (lower: better)
  std::string preset = "veryfast";  // libx264 speed preset
};

/// The off-screen OpenGL back end: OSMesa (libgearsim_pictures.so) or a surfaceless EGL
/// display (libgearsim_pictures_egl.so); both give Mesa's llvmpipe on a machine without a GPU.
enum class GlBackend { kOsMesa, kEgl };
inline constexpr const char* kGlBackendNames[] = {"osmesa", "egl"};

struct PictureRequest {
  GlBackend gl = GlBackend::kOsMesa;
  VideoSettings video_settings;  // the frame size (also of PNG frames), and the video's settings
  int samples = 4;               // MSAA samples
  bool edge_filter = false;      // instead of MSAA, the post-process edge filter
  std::optional<std::filesystem::path> video;  // an MP4 to encode, or none
};

/// A renderer with its encoder. Errors are thrown as std::runtime_error naming the problem.
class PictureBackend {
 public:
  virtual ~PictureBackend() = default;
  /// The GL context's description, for reports.
  virtual std::string Description() const = 0;
  /// Draws a frame; writes it to `png` when given, and queues it for the video when there is one.
  /// Returns the seconds spent waiting for the encoder's queue.
  virtual double Frame(const Snapshot& snapshot, const Camera& camera,
                       const std::filesystem::path* png) = 0;
  /// Finishes the video (renamed into place); without it the partial file is removed.
  virtual void Finish() = 0;
};

/// The picture module's one entry point, `extern "C"` so dlsym finds it by this name.
inline constexpr const char* kMakePictureBackend = "gearsim_make_picture_backend";
using MakePictureBackend = PictureBackend* (*)(const PictureRequest& request);

}  // namespace gearsim
