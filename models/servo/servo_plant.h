#pragma once

#include "models/disturbance.h"
#include "models/plant.h"
#include "models/servo/dc_motor.h"
#include "models/servo/gear_train.h"
#include "models/servo/sensor.h"

namespace gearsim::models {

/// A kick of the load: the angular impulse that would change the speed of the load side (load
/// and sensor gears) by speed_rad_s if the motor-load mesh were open, applied as a torque over
/// the one physics step that contains time_s. To knock a settled loop off its rest state.
struct LoadKick {
  double time_s = 0.0;
  double speed_rad_s = 0.0;  // 0: no kick
};

struct ServoParams {
  DcMotorParams motor;
  GearTrainParams train;
  PotentiometerParams sensor;
  double amplifier_limit_V = 5.0;  // linear amplifier saturated to +-limit
  Disturbance disturbance;
  LoadKick load_kick;
};

/// The DC servo: amplifier -> (+ disturbance) -> armature circuit -> rotor torque -> gear train
/// -> potentiometer. Command: amplifier input in V. Measurement: sensor voltage in V.
class ServoPlant final : public Plant {
 public:
  explicit ServoPlant(const ServoParams& params);

  void ApplyCommand(std::span<const double> command) override;
  void PreStep(double time_s, double dt_s) override;
  void StepPhysics(double dt_s) override;
  void PostStep(double time_s) override;
  void Measure(std::span<double> measurement) override;
  void TrueState(std::span<double> state) const override;
  void Record(SignalSink& sink) const override;
  void AddShapes(Snapshot& snapshot) const override;  // *_shapes.cc

  GearTrain& train() { return train_; }
  const GearTrain& train() const { return train_; }
  const DcMotor& motor() const { return motor_; }
  double applied_voltage_V() const { return applied_V_; }

 private:
  ServoParams params_;
  DcMotor motor_;
  GearTrain train_;
  Potentiometer sensor_;
  double sensor_to_load_ = 1.0;     // load angle per sensor-gear angle, z_s / z_l
  double load_side_inertia_ = 0.0;  // load and sensor gears at the load axis, kg m^2
  double saturated_V_ = 0.0;
  double applied_V_ = 0.0;
  double sensor_V_ = 0.0;
  // kLeapfrog: the command of the previous physics step.
  double previous_command_V_ = 0.0;
};

}  // namespace gearsim::models
