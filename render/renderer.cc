#include "render/renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "render/gl.h"
#include "render/gl_context.h"
#include "render/glyph_atlas.h"
#include "render/meshes.h"
#include "sim/core/memory.h"
#include "sim/core/units.h"

namespace gearsim::render {
namespace {

constexpr const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 model;
uniform mat4 view_projection;
out vec3 world_position;
out vec3 world_normal;
void main() {
  vec4 p = model * vec4(position, 1.0);
  world_position = p.xyz;
  world_normal = mat3(model) * normal;
  gl_Position = view_projection * p;
}
)";

// Blinn-Phong with a key and a fill light and a little ambient.
constexpr const char* kMeshFragment = R"(#version 330 core
in vec3 world_position;
in vec3 world_normal;
uniform vec3 colour;
uniform vec3 eye;
out vec4 result;
void main() {
  vec3 n = normalize(world_normal);
  vec3 v = normalize(eye - world_position);
  vec3 key = normalize(vec3(0.45, 0.75, 0.55));
  vec3 fill = normalize(vec3(-0.6, 0.2, 0.4));
  float diffuse = max(dot(n, key), 0.0) * 0.75 + max(dot(n, fill), 0.0) * 0.25;
  float specular = pow(max(dot(n, normalize(key + v)), 0.0), 48.0) * 0.35;
  result = vec4(colour * (0.22 + diffuse) + vec3(specular), 1.0);
}
)";

// Screen-space overlay: pixels from the top-left; text samples the glyph coverage.
constexpr const char* kOverlayVertex = R"(#version 330 core
layout(location = 0) in vec2 pixel;
layout(location = 1) in vec2 uv;
uniform vec2 viewport;
out vec2 texture_uv;
void main() {
  texture_uv = uv;
  gl_Position = vec4(2.0 * pixel.x / viewport.x - 1.0, 1.0 - 2.0 * pixel.y / viewport.y, 0.0, 1.0);
}
)";

constexpr const char* kOverlayFragment = R"(#version 330 core
in vec2 texture_uv;
uniform vec4 colour;
uniform int textured;
uniform sampler2D atlas;
out vec4 result;
void main() {
  float coverage = textured == 1 ? texture(atlas, texture_uv).r : 1.0;
  result = vec4(colour.rgb, colour.a * coverage);
}
)";

GLuint Compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("OpenGL shader: ") + log);
  }
  return shader;
}

GLuint Program(const char* vertex, const char* fragment) {
  const GLuint program = glCreateProgram();
  const GLuint vs = Compile(GL_VERTEX_SHADER, vertex), fs = Compile(GL_FRAGMENT_SHADER, fragment);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("OpenGL: shader program does not link");
  return program;
}

struct GpuMesh {
  ShapeGeometry spec;
  GLuint vao = 0, vbo = 0;
  GLsizei vertices = 0;
};

struct Framebuffer {
  GLuint fbo = 0, colour = 0, depth = 0;
};

Framebuffer MakeFramebuffer(int width, int height, int samples) {
  Framebuffer f;
  glGenFramebuffers(1, &f.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, f.fbo);
  glGenRenderbuffers(1, &f.colour);
  glBindRenderbuffer(GL_RENDERBUFFER, f.colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, f.colour);
  {
    glGenRenderbuffers(1, &f.depth);
    glBindRenderbuffer(GL_RENDERBUFFER, f.depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, f.depth);
  }
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("OpenGL: incomplete framebuffer");
  }
  return f;
}

Eigen::Matrix4f LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                       const Eigen::Vector3f& up) {
  const Eigen::Vector3f f = (target - eye).normalized();
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4f Perspective(float fov_y_rad, float aspect, float near, float far) {
  const float t = 1.0f / std::tan(0.5f * fov_y_rad);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (far + near) / (near - far);
  m(2, 3) = 2.0f * far * near / (near - far);
  m(3, 2) = -1.0f;
  return m;
}

Eigen::Vector3f ToVector(const std::array<double, 3>& a) {
  return {static_cast<float>(a[0]), static_cast<float>(a[1]), static_cast<float>(a[2])};
}

}  // namespace

struct Renderer::Impl {
  RenderOptions options;
  std::unique_ptr<GlContext> context;
  GLuint mesh_program = 0, overlay_program = 0;
  Framebuffer multisampled, resolved;
  int samples = 0;
  std::vector<GpuMesh> meshes;
  GlyphAtlas atlas;
  GLuint atlas_texture = 0;
  GLuint overlay_vao = 0, overlay_vbo = 0;
  std::vector<std::uint8_t> readback;  // RGBA, bottom row first

  explicit Impl(const RenderOptions& o)
      : options(o),
        context(CreateOffscreenContext()),
        atlas(o.font.empty() ? kDefaultFont : o.font, std::max(10, o.height / 36)) {
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples = std::clamp(o.samples, 0, static_cast<int>(max_samples));
    multisampled = MakeFramebuffer(o.width, o.height, samples);
    resolved = MakeFramebuffer(o.width, o.height, 0);
    mesh_program = Program(kMeshVertex, kMeshFragment);
    overlay_program = Program(kOverlayVertex, kOverlayFragment);
    glGenTextures(1, &atlas_texture);
    glBindTexture(GL_TEXTURE_2D, atlas_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, atlas.width(), atlas.height(), 0, GL_RED,
                 GL_UNSIGNED_BYTE, atlas.coverage().data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glGenVertexArrays(1, &overlay_vao);
    glGenBuffers(1, &overlay_vbo);
    glBindVertexArray(overlay_vao);
    glBindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float),
                          reinterpret_cast<void*>(2 * sizeof(float)));
  }

  const GpuMesh& MeshFor(const ShapeGeometry& spec) {
    for (const GpuMesh& m : meshes) {
      if (m.spec == spec) return m;
    }
    const Mesh mesh = BuildMesh(spec);
    GpuMesh gpu;
    gpu.spec = spec;
    gpu.vertices = static_cast<GLsizei>(mesh.vertices.size() / 6);
    glGenVertexArrays(1, &gpu.vao);
    glGenBuffers(1, &gpu.vbo);
    glBindVertexArray(gpu.vao);
    glBindBuffer(GL_ARRAY_BUFFER, gpu.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(float)),
                 mesh.vertices.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<void*>(3 * sizeof(float)));
    meshes.push_back(gpu);
    return meshes.back();
  }

  void DrawShapes(const Snapshot& snapshot, const Camera& camera) {
    const Eigen::Vector3f focus = ToVector(snapshot.focus);
    const float fov = static_cast<float>(DegToRad(camera.field_of_view_deg));
    const float distance = static_cast<float>(snapshot.extent_m) / std::tan(0.5f * fov) * 1.15f;
    Eigen::Vector3f direction(0.55f, 0.45f, 0.7f);  // iso
    Eigen::Vector3f up(0.0f, 1.0f, 0.0f);
    if (camera.preset == CameraPreset::kFront) direction = {0.0f, 0.0f, 1.0f};
    if (camera.preset == CameraPreset::kTop) {
      direction = {0.0f, 1.0f, 0.0f};
      up = {0.0f, 0.0f, -1.0f};
    }
    Eigen::Vector3f eye = focus + distance * direction.normalized();
    Eigen::Vector3f target = focus;
    if (camera.eye) eye = ToVector(*camera.eye);
    if (camera.target) target = ToVector(*camera.target);
    const float range = (eye - target).norm();
    const Eigen::Matrix4f view_projection =
        Perspective(fov, static_cast<float>(options.width) / options.height, 0.02f * range,
                    10.0f * range) *
        LookAt(eye, target, up);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glDisable(GL_BLEND);
    glUseProgram(mesh_program);
    glUniformMatrix4fv(glGetUniformLocation(mesh_program, "view_projection"), 1, GL_FALSE,
                       view_projection.data());
    glUniform3f(glGetUniformLocation(mesh_program, "eye"), eye.x(), eye.y(), eye.z());
    for (const Shape& shape : snapshot.shapes) {
      const GpuMesh& mesh = MeshFor(shape.mesh);
      Eigen::Affine3f model = Eigen::Affine3f::Identity();
      model.translate(ToVector(shape.position));
      model.rotate(
          Eigen::AngleAxisf(static_cast<float>(shape.angle_rad), Eigen::Vector3f::UnitZ()));
      model.rotate(
          Eigen::AngleAxisf(static_cast<float>(shape.tilt_x_rad), Eigen::Vector3f::UnitX()));
      glUniformMatrix4fv(glGetUniformLocation(mesh_program, "model"), 1, GL_FALSE,
                         model.matrix().data());
      glUniform3f(glGetUniformLocation(mesh_program, "colour"), shape.colour.r, shape.colour.g,
                  shape.colour.b);
      glBindVertexArray(mesh.vao);
      glDrawArrays(GL_TRIANGLES, 0, mesh.vertices);
    }
  }

  // Overlay primitives: (x, y, u, v) per vertex, pixels from the top-left.
  void Overlay(const std::vector<float>& vertices, GLenum mode, const Rgb& colour, float alpha,
               bool textured) {
    if (vertices.empty()) return;
    glBindVertexArray(overlay_vao);
    glBindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                 vertices.data(), GL_STREAM_DRAW);
    glUniform4f(glGetUniformLocation(overlay_program, "colour"), colour.r, colour.g, colour.b,
                alpha);
    glUniform1i(glGetUniformLocation(overlay_program, "textured"), textured ? 1 : 0);
    glDrawArrays(mode, 0, static_cast<GLsizei>(vertices.size() / 4));
  }

  static void Rectangle(std::vector<float>& v, float x0, float y0, float x1, float y1) {
    const float quad[] = {x0, y0, 0, 0, x1, y0, 0, 0, x1, y1, 0, 0,
                          x0, y0, 0, 0, x1, y1, 0, 0, x0, y1, 0, 0};
    v.insert(v.end(), std::begin(quad), std::end(quad));
  }

  void Text(const std::string& text, float x, float baseline, const Rgb& colour) {
    std::vector<float> v;
    const float w = static_cast<float>(atlas.width()), h = static_cast<float>(atlas.height());
    for (char c : text) {
      const Glyph& g = atlas.Get(c);
      const float x0 = x + g.left, y0 = baseline - g.top;
      const float x1 = x0 + g.width, y1 = y0 + g.height;
      const float u0 = g.x / w, u1 = (g.x + g.width) / w, v0 = g.y / h, v1 = (g.y + g.height) / h;
      const float quad[] = {x0, y0, u0, v0, x1, y0, u1, v0, x1, y1, u1, v1,
                            x0, y0, u0, v0, x1, y1, u1, v1, x0, y1, u0, v1};
      v.insert(v.end(), std::begin(quad), std::end(quad));
      x += static_cast<float>(g.advance);
    }
    glBindTexture(GL_TEXTURE_2D, atlas_texture);
    Overlay(v, GL_TRIANGLES, colour, 1.0f, true);
  }

  void DrawHud(const Snapshot& snapshot) {
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(overlay_program);
    glUniform2f(glGetUniformLocation(overlay_program, "viewport"),
                static_cast<float>(options.width), static_cast<float>(options.height));
    glUniform1i(glGetUniformLocation(overlay_program, "atlas"), 0);
    const float line = static_cast<float>(atlas.line_height());
    const float margin = 0.5f * line;
    const Rgb panel{0.08f, 0.09f, 0.11f}, white{0.96f, 0.96f, 0.96f};
    if (!snapshot.hud_lines.empty()) {
      std::size_t longest = 0;
      for (const auto& s : snapshot.hud_lines) longest = std::max(longest, s.size());
      const float advance = static_cast<float>(atlas.Get('M').advance);
      std::vector<float> v;
      Rectangle(v, margin, margin, 2 * margin + advance * longest,
                margin + line * (snapshot.hud_lines.size() + 0.4f));
      Overlay(v, GL_TRIANGLES, panel, 0.6f, false);
      for (std::size_t i = 0; i < snapshot.hud_lines.size(); ++i) {
        Text(snapshot.hud_lines[i], 1.5f * margin, margin + line * (i + 1), white);
      }
    }
    const StripChart& chart = snapshot.chart;
    if (chart.output.size() < 2) return;
    const float w = 0.32f * options.width, h = 0.24f * options.height;
    const float x0 = options.width - margin - w, y0 = options.height - margin - h;
    std::vector<float> v;
    Rectangle(v, x0, y0, x0 + w, y0 + h);
    Overlay(v, GL_TRIANGLES, panel, 0.6f, false);
    float low = chart.output[0], high = chart.output[0];
    for (const auto* series : {&chart.reference, &chart.output}) {
      for (float s : *series) {
        low = std::min(low, s);
        high = std::max(high, s);
      }
    }
    if (high - low < 1e-12f) high = low + 1.0f;
    const float pad = 0.1f * (high - low);
    low -= pad;
    high += pad;
    const float top = y0 + line * 1.2f, bottom = y0 + h - 0.3f * line;
    auto strip = [&](const std::vector<float>& series, const Rgb& colour) {
      std::vector<float> p;
      for (std::size_t i = 0; i < series.size(); ++i) {
        const float x = x0 + 0.3f * line + (w - 0.6f * line) * i / (series.size() - 1.0f);
        const float y = bottom - (bottom - top) * (series[i] - low) / (high - low);
        p.insert(p.end(), {x, y, 0.0f, 0.0f});
      }
      Overlay(p, GL_LINE_STRIP, colour, 1.0f, false);
    };
    strip(chart.reference, {0.45f, 0.75f, 1.0f});
    strip(chart.output, {1.0f, 0.62f, 0.2f});
    Text(chart.label, x0 + 0.3f * line, y0 + line, white);
  }

  Image Draw(const Snapshot& snapshot, const Camera& camera) {
    context->MakeCurrent();
    glBindFramebuffer(GL_FRAMEBUFFER, multisampled.fbo);
    glViewport(0, 0, options.width, options.height);
    glClearColor(0.86f, 0.88f, 0.9f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    DrawShapes(snapshot, camera);
    if (options.hud) DrawHud(snapshot);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, multisampled.fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved.fbo);
    glBlitFramebuffer(0, 0, options.width, options.height, 0, 0, options.width, options.height,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolved.fbo);
    Image image;
    image.width = options.width;
    image.height = options.height;
    // RGBA is llvmpipe's own layout, so the read is a copy; alpha is dropped while flipping rows.
    readback.resize(static_cast<std::size_t>(options.width) * options.height * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, options.width, options.height, GL_RGBA, GL_UNSIGNED_BYTE, readback.data());
    image.rgb.resize(static_cast<std::size_t>(options.width) * options.height * 3);
    for (int y = 0; y < options.height; ++y) {
      const std::uint8_t* source =
          readback.data() + static_cast<std::size_t>(options.height - 1 - y) * options.width * 4;
      std::uint8_t* target = image.rgb.data() + static_cast<std::size_t>(y) * options.width * 3;
      for (int x = 0; x < options.width; ++x, source += 4, target += 3) {
        target[0] = source[0];
        target[1] = source[1];
        target[2] = source[2];
      }
    }
    if (glGetError() != GL_NO_ERROR) throw std::runtime_error("OpenGL: error while drawing");
    return image;
  }
};

Renderer::Renderer(const RenderOptions& options) {
  if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192) {
    throw std::runtime_error("render size: expected 16..8192 pixels per side");
  }
  if (options.malloc_fix) KeepLargeAllocationsOnTheHeap();
  impl_ = std::make_unique<Impl>(options);
}

Renderer::~Renderer() = default;

Image Renderer::Draw(const Snapshot& snapshot, const Camera& camera) {
  return impl_->Draw(snapshot, camera);
}

std::string Renderer::Description() const { return impl_->context->Description(); }
int Renderer::samples() const { return impl_->samples; }

}  // namespace gearsim::render
