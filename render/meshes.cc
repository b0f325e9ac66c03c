#include "render/meshes.h"

#include <cmath>
#include <stdexcept>

#include "sim/core/gear_geometry.h"
#include "sim/core/units.h"

namespace gearsim::render {
namespace {

struct Builder {
  Mesh mesh;
  void Vertex(const std::array<double, 3>& p, const std::array<double, 3>& n) {
    for (double v : p) mesh.vertices.push_back(static_cast<float>(v));
    for (double v : n) mesh.vertices.push_back(static_cast<float>(v));
  }
  // A triangle with one flat normal (from the winding: counter-clockwise seen from outside).
  void Triangle(const std::array<double, 3>& a, const std::array<double, 3>& b,
                const std::array<double, 3>& c) {
    const std::array<double, 3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const std::array<double, 3> v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                            u[0] * v[1] - u[1] * v[0]};
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (length == 0.0) return;  // degenerate: nothing to draw
    for (double& x : n) x /= length;
    Vertex(a, n);
    Vertex(b, n);
    Vertex(c, n);
  }
  void Quad(const std::array<double, 3>& a, const std::array<double, 3>& b,
            const std::array<double, 3>& c, const std::array<double, 3>& d) {
    Triangle(a, b, c);
    Triangle(a, c, d);
  }
};

// A prism over a star-shaped outline (every ray from the origin crosses it once): two fans and
// the side walls.
Mesh Extrude(const std::vector<std::array<double, 2>>& outline, double height) {
  Builder b;
  const double top = 0.5 * height, bottom = -0.5 * height;
  const std::size_t n = outline.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = outline[i];
    const auto& q = outline[(i + 1) % n];
    b.Triangle({0, 0, top}, {p[0], p[1], top}, {q[0], q[1], top});
    b.Triangle({0, 0, bottom}, {q[0], q[1], bottom}, {p[0], p[1], bottom});
    b.Quad({p[0], p[1], bottom}, {q[0], q[1], bottom}, {q[0], q[1], top}, {p[0], p[1], top});
  }
  return b.mesh;
}

Mesh Box(const std::array<double, 3>& size) {
  const double x = 0.5 * size[0], y = 0.5 * size[1], z = 0.5 * size[2];
  Builder b;
  b.Quad({-x, -y, z}, {x, -y, z}, {x, y, z}, {-x, y, z});      // +z
  b.Quad({-x, y, -z}, {x, y, -z}, {x, -y, -z}, {-x, -y, -z});  // -z
  b.Quad({x, -y, -z}, {x, y, -z}, {x, y, z}, {x, -y, z});      // +x
  b.Quad({-x, y, -z}, {-x, -y, -z}, {-x, -y, z}, {-x, y, z});  // -x
  b.Quad({x, y, -z}, {-x, y, -z}, {-x, y, z}, {x, y, z});      // +y
  b.Quad({-x, -y, -z}, {x, -y, -z}, {x, -y, z}, {-x, -y, z});  // -y
  return b.mesh;
}

Mesh Cylinder(double radius, double height) {
  std::vector<std::array<double, 2>> circle;
  constexpr int kSegments = 48;
  for (int i = 0; i < kSegments; ++i) {
    const double a = 2.0 * kPi * i / kSegments;
    circle.push_back({radius * std::cos(a), radius * std::sin(a)});
  }
  return Extrude(circle, height);
}

Mesh Sphere(double radius) {
  constexpr int kRings = 16, kSegments = 32;
  Builder b;
  auto point = [&](int ring, int segment) -> std::array<double, 3> {
    const double theta = kPi * ring / kRings, phi = 2.0 * kPi * segment / kSegments;
    return {radius * std::sin(theta) * std::cos(phi), radius * std::sin(theta) * std::sin(phi),
            radius * std::cos(theta)};
  };
  for (int r = 0; r < kRings; ++r) {
    for (int s = 0; s < kSegments; ++s) {
      const auto a = point(r, s), c = point(r + 1, s + 1);
      const auto bb = point(r + 1, s), d = point(r, s + 1);
      // Smooth normals: the position direction (the pole rows' degenerate halves draw nothing).
      for (const auto& tri : {std::array{a, bb, c}, std::array{a, c, d}}) {
        for (const auto& p : tri) b.Vertex(p, {p[0] / radius, p[1] / radius, p[2] / radius});
      }
    }
  }
  return b.mesh;
}

}  // namespace

Mesh BuildMesh(const ShapeGeometry& spec) {
  switch (spec.kind) {
    case ShapeGeometry::Kind::kSpurGear:
      return Extrude(WheelOutline(spec.wheel, spec.flank_samples), spec.wheel.face_width_m);
    case ShapeGeometry::Kind::kBox:
      return Box(spec.size);
    case ShapeGeometry::Kind::kCylinder:
      return Cylinder(spec.radius_m, spec.size[2]);
    case ShapeGeometry::Kind::kSphere:
      return Sphere(spec.radius_m);
  }
  return {};
}

}  // namespace gearsim::render
