// What the servo looks like: involute gears in the plane z = 0 (axes along z), the load gear at
// the origin, the motor gear to its left, the sensor gear to its right; the motor and gearhead
// housing and the potentiometer behind them, a base plate below, a pointer on the load gear.

#include <algorithm>
#include <cmath>

#include "models/servo/servo_plant.h"
#include "sim/core/units.h"

namespace gearsim::models {
namespace {

// The drawn wheel: the simulated one for a wheel in a tooth mesh (its own thinning, at the
// centre distance it runs at); otherwise thinned by the play of its lumped mesh, which is shown
// on the driving wheels.
ShapeGeometry Gear(const GearSpec& g, bool teeth, double lumped_play_arc_m) {
  ShapeGeometry m;
  m.kind = ShapeGeometry::Kind::kSpurGear;
  m.wheel = g;
  if (!teeth) m.wheel.thinning_m = lumped_play_arc_m;
  return m;
}

ShapeGeometry Box(double x, double y, double z) {
  ShapeGeometry m;
  m.kind = ShapeGeometry::Kind::kBox;
  m.size = {x, y, z};
  return m;
}

ShapeGeometry Cylinder(double radius, double length) {
  ShapeGeometry m;
  m.kind = ShapeGeometry::Kind::kCylinder;
  m.radius_m = radius;
  m.size = {0.0, 0.0, length};
  return m;
}

}  // namespace

void ServoPlant::AddShapes(Snapshot& snapshot) const {
  const GearTrainParams& p = params_.train;
  const TrainLayout layout = LayoutOf(p);
  const double r_motor = p.motor_gear.reference_radius_m();
  const double r_load = p.load_gear.reference_radius_m();
  const double r_sensor = p.sensor_gear.reference_radius_m();
  const double x_motor = layout.centre_m[1][0], x_sensor = layout.centre_m[3][0];
  const auto sense = PhysicalSense();
  auto angle = [&](Body b) { return sense[static_cast<int>(b)] * train_.angle_rad(b); };
  const Rgb steel{0.72f, 0.74f, 0.78f}, brass{0.85f, 0.68f, 0.32f}, dark{0.22f, 0.23f, 0.26f},
      red{0.9f, 0.08f, 0.06f}, plate{0.46f, 0.5f, 0.56f};
  const bool ml_teeth = p.motor_load.law == ContactLaw::kTeeth;
  const bool ls_teeth = p.load_sensor.law == ContactLaw::kTeeth;
  snapshot.shapes.push_back({Gear(p.motor_gear, ml_teeth, p.motor_load.backlash_rad * r_load),
                             {x_motor, 0.0, 0.0},
                             layout.phase_rad[1] + angle(Body::kMotorGear),
                             0.0,
                             steel});
  snapshot.shapes.push_back({Gear(p.load_gear, ml_teeth || ls_teeth, 0.0),
                             {0.0, 0.0, 0.0},
                             layout.phase_rad[2] + angle(Body::kLoadGear),
                             0.0,
                             brass});
  snapshot.shapes.push_back({Gear(p.sensor_gear, ls_teeth, p.load_sensor.backlash_rad * r_sensor),
                             {x_sensor, 0.0, 0.0},
                             layout.phase_rad[3] + angle(Body::kSensorGear),
                             0.0,
                             steel});
  const double w =
      std::max({p.motor_gear.face_width_m, p.load_gear.face_width_m, p.sensor_gear.face_width_m});
  // The pointer: from the hub to the pitch circle on the load gear's front face, at its angle.
  const double pointer = 0.8 * r_load;
  const double a = angle(Body::kLoadGear);
  snapshot.shapes.push_back({Box(pointer, 0.12 * r_load, 0.2 * w),
                             {0.5 * pointer * std::cos(a), 0.5 * pointer * std::sin(a), 0.6 * w},
                             a,
                             0.0,
                             red});
  // Motor with gearhead behind the motor gear, potentiometer behind the sensor gear, shafts.
  const double motor_length = 4.0 * r_motor;
  snapshot.shapes.push_back({Cylinder(0.8 * r_motor, motor_length),
                             {x_motor, 0.0, -0.5 * motor_length - w},
                             angle(Body::kRotor),
                             0.0,
                             dark});
  snapshot.shapes.push_back({Cylinder(0.55 * r_sensor, 1.5 * r_sensor),
                             {x_sensor, 0.0, -0.75 * r_sensor - w},
                             0.0,
                             0.0,
                             {0.2f, 0.35f, 0.6f}});
  for (double x : {x_motor, 0.0, x_sensor}) {
    snapshot.shapes.push_back({Cylinder(0.12 * r_load, 3.0 * w), {x, 0.0, 0.0}, 0.0, 0.0, dark});
  }
  const double r_max = std::max({r_motor, r_load, r_sensor}) + p.load_gear.module_m;
  const double plate_width = x_sensor - x_motor + 2.0 * r_max + 0.01;
  snapshot.shapes.push_back({Box(plate_width, 0.004, motor_length + 4.0 * w),
                             {0.5 * (x_motor + x_sensor), -r_max - 0.006, -0.5 * motor_length},
                             0.0,
                             0.0,
                             plate});
  snapshot.focus = {0.5 * (x_motor + x_sensor), 0.0, 0.0};
  snapshot.extent_m = 0.5 * (x_sensor - x_motor) + r_max + 0.005;
}

}  // namespace gearsim::models
