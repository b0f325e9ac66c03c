#pragma once
// Triangle meshes for the snapshot's shapes: involute spur gears and primitives.

#include <vector>

#include "sim/core/snapshot.h"

namespace gearsim::render {

/// Non-indexed triangles, 6 floats per vertex: position (m) and unit normal.
struct Mesh {
  std::vector<float> vertices;
  std::size_t triangle_count() const { return vertices.size() / 18; }
};

/// A spur gear is the outline of sim/core/gear_geometry.h (WheelOutline) extruded.
Mesh BuildMesh(const ShapeGeometry& spec);

}  // namespace gearsim::render
