#include "render/meshes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gearsim::render {
namespace {

ShapeGeometry Gear(int teeth) {
  ShapeGeometry m;
  m.kind = ShapeGeometry::Kind::kSpurGear;
  m.wheel.teeth = teeth;
  m.wheel.module_m = 0.5e-3;
  m.wheel.face_width_m = 4e-3;
  return m;
}

std::vector<std::array<double, 2>> Outline(const ShapeGeometry& gear) {
  return WheelOutline(gear.wheel, gear.flank_samples);
}

double Radius(const std::array<double, 2>& p) { return std::hypot(p[0], p[1]); }

// The outline's tips (runs at the addendum circle) counted back: one per tooth; its radii span
// exactly dedendum to addendum, r_p -+ (1.25 m, m).
TEST(MeshesTest, GearOutlineHasTheTeethAndRadii) {
  for (int teeth : {12, 17, 40, 61}) {
    const auto outline = Outline(Gear(teeth));
    const double rp = 0.5 * 0.5e-3 * teeth, m = 0.5e-3;
    int tips = 0;
    double low = INFINITY, high = 0.0;
    for (std::size_t i = 0; i < outline.size(); ++i) {
      const double r = Radius(outline[i]);
      low = std::min(low, r);
      high = std::max(high, r);
      const bool at_tip = std::abs(r - (rp + m)) < 1e-12;
      const bool previous_at_tip =
          std::abs(Radius(outline[(i + outline.size() - 1) % outline.size()]) - (rp + m)) < 1e-12;
      tips += at_tip && !previous_at_tip;
    }
    EXPECT_EQ(tips, teeth);
    EXPECT_NEAR(high, rp + m, 1e-12);
    EXPECT_NEAR(low, rp - 1.25 * m, 1e-12);
  }
}

TEST(MeshesTest, PrimitivesAreClosedWithUnitNormals) {
  ShapeGeometry box;
  box.kind = ShapeGeometry::Kind::kBox;
  box.size = {1, 2, 3};
  EXPECT_EQ(BuildMesh(box).triangle_count(), 12u);
  ShapeGeometry gear = Gear(40);
  const Mesh mesh = BuildMesh(gear);
  // Closed: the area-weighted normals of all triangles sum to zero; the front fans (normal +z)
  // cover exactly the outline's area (shoelace).
  const auto outline = Outline(gear);
  double shoelace = 0.0;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const auto& p = outline[i];
    const auto& q = outline[(i + 1) % outline.size()];
    shoelace += 0.5 * (p[0] * q[1] - q[0] * p[1]);
  }
  double sum[3] = {0, 0, 0}, total = 0.0, front = 0.0;
  for (std::size_t t = 0; t < mesh.vertices.size(); t += 18) {
    const float* a = &mesh.vertices[t];
    const float* b = &mesh.vertices[t + 6];
    const float* c = &mesh.vertices[t + 12];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                         u[0] * v[1] - u[1] * v[0]};
    for (int k = 0; k < 3; ++k) sum[k] += 0.5 * n[k];
    total += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (a[5] > 0.99f) front += 0.5 * n[2];
  }
  for (double s : sum) EXPECT_LT(std::abs(s), 1e-6 * total);
  EXPECT_NEAR(front, shoelace, 1e-5 * shoelace);  // float vertices
  for (std::size_t v = 0; v < mesh.vertices.size(); v += 6) {
    const float* n = &mesh.vertices[v + 3];
    EXPECT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-5);
  }
}

}  // namespace
}  // namespace gearsim::render
