#pragma once
// H.264 (yuv420p) in MP4 through libavcodec, libswscale and libavformat. Frames are converted and
// encoded on a second thread, so the simulation and the renderer only wait when it falls behind
// by more than a few frames.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "render/image.h"
#include "sim/core/pictures.h"

namespace gearsim::render {

using gearsim::VideoSettings;  // sim/core/pictures.h: the run asks for it without this library

class VideoEncoder {
 public:
  /// Opens `path` (written as path + ".partial" and renamed by Finish). Throws std::runtime_error
  /// naming the file and the libav error.
  /// `prepare`, when given, changes each frame on the encoder's thread before it is converted
  /// (the edge filter, so that it overlaps the drawing of the next frame).
  VideoEncoder(const std::filesystem::path& path, const VideoSettings& settings,
               std::function<void(Image&)> prepare = {});
  ~VideoEncoder();  // without Finish the partial file is removed
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// Queues one frame of the settings' size; frame i is shown at i / fps.
  void Push(Image frame);
  /// Drains the queue, flushes the encoder, writes the trailer and renames the file into place.
  void Finish();
  int frames_pushed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gearsim::render
