// What the servo looks like: involute gears in the plane z = 0 (axes along z), the load gear at
// the origin, the motor gear to its left, the sensor gear to its right; the motor and gearhead
// housing and the potentiometer behind them, a base plate below, a pointer on the load gear.

#include <algorithm>
#include <cmath>

#include "models/servo_plant.h"
#include "sim/core/units.h"

namespace gearsim::models {
namespace {

// x - pitch * round(x / pitch): in [-pitch/2, pitch/2].
double Wrap(double x, double pitch) { return x - pitch * std::round(x / pitch); }

ShapeGeometry Gear(const GearSpec& g, double thinning_m) {
  ShapeGeometry m;
  m.kind = ShapeGeometry::Kind::kSpurGear;
  m.teeth = g.teeth;
  m.module_m = g.module_m;
  m.face_width_m = g.face_width_m;
  m.thinning_m = thinning_m;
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
  const double r_motor = 0.5 * p.motor_gear.module_m * p.motor_gear.teeth;
  const double r_load = 0.5 * p.load_gear.module_m * p.load_gear.teeth;
  const double r_sensor = 0.5 * p.sensor_gear.module_m * p.sensor_gear.teeth;
  const double x_motor = -(r_motor + r_load), x_sensor = r_load + r_sensor;
  const double pitch_load = 2.0 * kPi / p.load_gear.teeth;
  const double circular_pitch = kPi * p.load_gear.module_m;
  // Zero angles put every play in its middle: the load gear's tooth 0 points at the sensor gear,
  // which shows it a space; the motor gear's teeth interleave with the load gear's at angle pi.
  const double sensor_phase = kPi - kPi / p.sensor_gear.teeth;
  const double load_offset = Wrap(kPi, pitch_load) * r_load;  // load tooth arc from the line
  const double motor_phase = -(0.5 * circular_pitch - load_offset) / r_motor;
  const auto sense = PhysicalSense();
  auto angle = [&](Body b) { return sense[static_cast<int>(b)] * train_.angle_rad(b); };
  const Rgb steel{0.72f, 0.74f, 0.78f}, brass{0.85f, 0.68f, 0.32f}, dark{0.22f, 0.23f, 0.26f},
      red{0.9f, 0.08f, 0.06f}, plate{0.46f, 0.5f, 0.56f};
  // The play is shown on the driving wheels: their teeth are thinner by the mesh's arc of play.
  snapshot.shapes.push_back({Gear(p.motor_gear, p.motor_load.backlash_rad * r_load),
                             {x_motor, 0.0, 0.0},
                             motor_phase + angle(Body::kMotorGear),
                             0.0,
                             steel});
  snapshot.shapes.push_back(
      {Gear(p.load_gear, 0.0), {0.0, 0.0, 0.0}, angle(Body::kLoadGear), 0.0, brass});
  snapshot.shapes.push_back({Gear(p.sensor_gear, p.load_sensor.backlash_rad * r_sensor),
                             {x_sensor, 0.0, 0.0},
                             sensor_phase + angle(Body::kSensorGear),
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
