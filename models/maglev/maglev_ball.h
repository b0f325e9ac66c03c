#pragma once
// The magnetic levitation plant: a steel ball under an electromagnet (docs/model.md, section 2).

#include <Eigen/Dense>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "models/disturbance.h"
#include "models/maglev/position_noise.h"
#include "models/plant.h"

namespace gearsim::models {

/// The parameters of docs/model.md, with the per-student offsets alpha, beta, gamma already added.
struct MaglevParams {
  double mass_kg = 0.20;
  double inductance_H = 0.5;                  // 0.5 + alpha
  double resistance_ohm = 50.0;               // 50 + beta
  double force_constant_N_m2_per_A2 = 19.62;  // K_m = 19.62 + gamma
  double damping_N_s_per_m = 0.1;             // b
  double gravity_m_s2 = 9.81;
  double nominal_voltage_V = 5.0;  // V: the operating point's coil voltage
  double ball_radius_m = 0.0183;   // a 0.2 kg steel ball
  double floor_gap_m = 0.6;        // magnet face to floor
  double restitution = 0.3;        // of the ball against the magnet and the floor
  /// Below this gap the force law K i^2 / h^2 (valid for h > 0) is held at its value here: the
  /// ball is then in contact with the magnet face, which carries the rest.
  double min_gap_m = 1e-4;
  double amplifier_min_V = 0.0;
  double amplifier_max_V = 12.0;
  Disturbance disturbance;           // volts added after the amplifier
  PositionNoiseParams sensor_noise;  // on the measured gap
  double sample_period_s = 1e-4;     // the control period, at which the sensor is sampled
  // Initial state.
  double initial_gap_m = 0.0;  // 0 = the operating point h_eq
  double initial_speed_m_s = 0.0;
  double initial_current_A = -1.0;  // < 0 = the operating point i_eq

  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// The operating point for v = V:  i_eq = V/R,  h_eq = i_eq sqrt(K_m / (m g)).
struct MaglevOperatingPoint {
  double gap_m = 0.0;
  double current_A = 0.0;
  double voltage_V = 0.0;
};
MaglevOperatingPoint OperatingPoint(const MaglevParams& params);

/// The linearization (docs/model.md, section 2) at the operating point, state [h, h', i], input v:
///   A = [[0, 1, 0], [2g/h_eq, -b/m, -2g/i_eq], [0, 0, -R/L]],  B = [0, 0, 1/L].
struct MaglevLinearModel {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};
MaglevLinearModel LinearizeMaglev(const MaglevParams& params);

/// The ball is a Bullet rigid sphere that moves only vertically (linear factor z, no rotation);
/// the magnet face and the floor are static Bullet boxes, so touching either is a real contact.
/// h is the gap between the magnet face and the top of the ball (positive down), so the ball's
/// centre is h + r below the face. Every physics step: the coil L di/dt + R i = v is integrated
/// exactly; the magnetic force K_m <i^2> / max(h, min_gap)^2 (exact mean of i^2 over the step),
/// viscous -b h' and gravity act on the ball.
///
/// Command: the controller's deviation from V (the actuator adds V back, then saturates to the
/// amplifier range, then adds the disturbance). Measurement: [h - h_eq (m), i - i_eq (A)].
class MaglevBall final : public Plant {
 public:
  explicit MaglevBall(const MaglevParams& params);
  ~MaglevBall() override;

  void ApplyCommand(std::span<const double> command) override;
  void PreStep(double time_s, double dt_s) override;
  void StepPhysics(double dt_s) override;
  void PostStep(double time_s) override;
  void Measure(std::span<double> measurement) override;
  void TrueState(std::span<double> state) const override;
  void Record(SignalSink& sink) const override;
  void AddShapes(Snapshot& snapshot) const override;  // *_shapes.cc

  double gap_m() const;
  double speed_m_s() const;  // dh/dt, positive down
  double current_A() const { return current_A_; }
  /// Sets h, dh/dt and i directly (tests, initial conditions).
  void SetState(double gap_m, double speed_m_s, double current_A);
  /// Sets the coil voltage directly (bypassing the controller's deviation convention).
  void SetVoltage(double volts) { commanded_V_ = volts; }
  const MaglevOperatingPoint& operating_point() const { return operating_point_; }
  /// The ball's contacts: "ball touched the magnet", "ball hit the floor".
  std::span<const PlantEvent> events() const override { return events_; }

 private:
  struct Impl;
  MaglevParams params_;
  MaglevOperatingPoint operating_point_;
  std::unique_ptr<Impl> impl_;
  PositionNoise noise_;
  double time_s_ = 0.0;  // of the last physics step's end, for the sensor noise
  double measured_gap_m_ = 0.0;
  double commanded_V_ = 0.0;  // after the amplifier
  double applied_V_ = 0.0;    // plus the disturbance
  double current_A_ = 0.0;
  double force_N_ = 0.0;
  bool touching_magnet_ = false;
  bool touching_floor_ = false;
  std::vector<PlantEvent> events_;
};

}  // namespace gearsim::models
