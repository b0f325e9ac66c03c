// libgearsim_pictures.so: the renderer, the PNG writer and the video encoder behind
// PictureBackend (sim/core/pictures.h), opened by a run only when it draws.

#include <chrono>
#include <memory>

#include "render/image.h"
#include "render/renderer.h"
#include "render/video_encoder.h"
#include "sim/core/pictures.h"

namespace gearsim::render {
namespace {

class RenderBackend final : public PictureBackend {
 public:
  explicit RenderBackend(const PictureRequest& request) : renderer_(OptionsOf(request)) {
    if (request.video) {
      encoder_ = std::make_unique<VideoEncoder>(*request.video, request.video_settings);
    }
  }

  std::string Description() const override { return renderer_.Description(); }

  double Frame(const Snapshot& snapshot, const Camera& camera,
               const std::filesystem::path* png) override {
    Image image = renderer_.Draw(snapshot, camera);
    if (png) WritePng(*png, image);
    if (!encoder_) return 0.0;
    const auto start = std::chrono::steady_clock::now();
    encoder_->Push(std::move(image));
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  void Finish() override {
    if (encoder_) encoder_->Finish();
  }

 private:
  static RenderOptions OptionsOf(const PictureRequest& request) {
    RenderOptions options;
    options.width = request.video_settings.width;
    options.height = request.video_settings.height;
    options.samples = request.samples;
    return options;
  }

  Renderer renderer_;
  std::unique_ptr<VideoEncoder> encoder_;
};

}  // namespace
}  // namespace gearsim::render

extern "C" __attribute__((visibility("default"))) gearsim::PictureBackend*
gearsim_make_picture_backend(const gearsim::PictureRequest& request) {
  return new gearsim::render::RenderBackend(request);
}
