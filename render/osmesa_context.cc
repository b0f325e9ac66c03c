// The OSMesa back end of GlContext.

#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

#include "render/gl.h"
#include "render/gl_context.h"

namespace gearsim::render {
namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext() {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_) throw std::runtime_error("OSMesa: cannot create a core-profile 3.3 context");
    MakeCurrent();
  }
  ~OsMesaContext() override { OSMesaDestroyContext(context_); }
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  void MakeCurrent() override {
    // The drawing goes to framebuffer objects; the window-system buffer only has to exist.
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kSide, kSide)) {
      throw std::runtime_error("OSMesa: cannot make the context current");
    }
  }

  std::string Description() const override {
    return std::string("OSMesa, ") + reinterpret_cast<const char*>(glGetString(GL_VERSION)) + ", " +
           reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  }

 private:
  static constexpr int kSide = 16;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(kSide * kSide * 4);
};

}  // namespace

std::unique_ptr<GlContext> CreateOffscreenContext() { return std::make_unique<OsMesaContext>(); }

}  // namespace gearsim::render
