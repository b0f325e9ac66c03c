// libgearsim_pictures.so: the renderer, the PNG writer and the video encoder behind
// PictureBackend (sim/core/pictures.h), opened by a run only when it draws.

#include <chrono>
#include <memory>

#include "render/edge_filter.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/video_encoder.h"
#include "sim/core/pictures.h"

namespace gearsim::render {
namespace {

class RenderBackend final : public PictureBackend {
 public:
  // With the edge filter, the renderer draws one sample per pixel and the filter runs where the
  // frame goes: on the encoder's thread for the video, overlapping the next frame's drawing, and
  // here for a PNG frame.
  explicit RenderBackend(const PictureRequest& request)
      : renderer_(OptionsOf(request)), edge_filter_(request.edge_filter) {
    if (request.video) {
      std::function<void(Image&)> prepare;
      if (edge_filter_) prepare = [this](Image& image) { video_filter_.Apply(image); };
      encoder_ = std::make_unique<VideoEncoder>(*request.video, request.video_settings, prepare);
    }
  }

  std::string Description() const override { return renderer_.Description(); }

  double Frame(const Snapshot& snapshot, const Camera& camera,
               const std::filesystem::path* png) override {
    Image image = renderer_.Draw(snapshot, camera);
    if (png) {
      if (edge_filter_) {
        Image filtered = image;
        png_filter_.Apply(filtered);
        WritePng(*png, filtered);
      } else {
        WritePng(*png, image);
      }
    }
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
    options.samples = request.edge_filter ? 0 : request.samples;
    return options;
  }

  Renderer renderer_;
  bool edge_filter_;
  EdgeFilter png_filter_, video_filter_;  // each keeps its buffers; one per thread
  std::unique_ptr<VideoEncoder> encoder_;
};

}  // namespace
}  // namespace gearsim::render

extern "C" __attribute__((visibility("default"))) gearsim::PictureBackend*
gearsim_make_picture_backend(const gearsim::PictureRequest& request) {
  return new gearsim::render::RenderBackend(request);
}
