#pragma once
// Triangle meshes for the snapshot's shapes: procedural involute spur gears and primitives.

#include <vector>

#include "sim/core/snapshot.h"

namespace gearsim::render {

/// Non-indexed triangles, 6 floats per vertex: position (m) and unit normal.
struct Mesh {
  std::vector<float> vertices;
  std::size_t triangle_count() const { return vertices.size() / 18; }
};

Mesh BuildMesh(const ShapeGeometry& spec);

/// The outline of a spur gear in its plane, counter-clockwise, as (x, y) pairs: per tooth the
/// root arc, the involute flank up to the addendum circle, the tip land and the other flank.
/// Pressure angle 20 deg, addendum m, dedendum 1.25 m.
std::vector<std::array<double, 2>> GearOutline(const ShapeGeometry& spec);

}  // namespace gearsim::render
