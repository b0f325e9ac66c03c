// What the levitated ball looks like, y up: the electromagnet above the face y = 0, the ball
// below it at its gap, the floor, a frame, and a marker at h_eq.

#include <cmath>

#include "models/maglev/maglev_ball.h"
#include "sim/core/units.h"

namespace gearsim::models {
namespace {

ShapeGeometry Box(double x, double y, double z) {
  ShapeGeometry m;
  m.kind = ShapeGeometry::Kind::kBox;
  m.size = {x, y, z};
  return m;
}

// A cylinder with a vertical axis (the mesh's axis z turned onto y by the shape's tilt).
Shape Upright(double radius, double height, double centre_y, Rgb colour) {
  ShapeGeometry m;
  m.kind = ShapeGeometry::Kind::kCylinder;
  m.radius_m = radius;
  m.size = {0.0, 0.0, height};
  return {m, {0.0, centre_y, 0.0}, 0.0, -0.5 * kPi, colour};
}

}  // namespace

void MaglevBall::AddShapes(Snapshot& snapshot) const {
  const double r = params_.ball_radius_m, h = gap_m(), h_eq = operating_point_.gap_m;
  const double floor = params_.floor_gap_m;
  const Rgb copper{0.78f, 0.45f, 0.2f}, iron{0.3f, 0.31f, 0.34f}, frame{0.5f, 0.53f, 0.58f},
      marker{0.9f, 0.1f, 0.08f};
  snapshot.shapes.push_back(Upright(2.2 * r, 3.0 * r, 1.8 * r, copper));  // coil
  snapshot.shapes.push_back(Upright(0.9 * r, 0.6 * r, 0.3 * r, iron));    // pole face
  ShapeGeometry sphere;
  sphere.kind = ShapeGeometry::Kind::kSphere;
  sphere.radius_m = r;
  snapshot.shapes.push_back({sphere, {0.0, -(h + r), 0.0}, 0.0, 0.0, {0.8f, 0.82f, 0.86f}});
  // The marker: where the ball's centre sits at the operating point.
  snapshot.shapes.push_back(
      {Box(1.2 * r, 0.08 * r, 0.08 * r), {-2.2 * r, -(h_eq + r), 0.0}, 0.0, 0.0, marker});
  const double half_width = 5.0 * r, post = 0.4 * r;
  snapshot.shapes.push_back(
      {Box(2.0 * half_width + post, 0.4 * r, 1.5 * r), {0.0, 3.5 * r, 0.0}, 0.0, 0.0, frame});
  for (double x : {-half_width, half_width}) {
    snapshot.shapes.push_back(
        {Box(post, floor + 3.7 * r, post), {x, 0.5 * (3.7 * r - floor), 0.0}, 0.0, 0.0, frame});
  }
  snapshot.shapes.push_back({Box(2.0 * half_width + 4.0 * r, 0.3 * r, 4.0 * r),
                             {0.0, -floor - 0.15 * r, 0.0},
                             0.0,
                             0.0,
                             iron});
  // Framed on the magnet, the ball and the marker.
  snapshot.focus = {0.0, -0.5 * (h_eq + 2.0 * r), 0.0};
  snapshot.extent_m = 0.5 * h_eq + 5.0 * r;
}

}  // namespace gearsim::models
