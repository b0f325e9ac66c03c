#pragma once
// Something the simulator can drive, sense and record. Bullet stays behind this interface.

#include <span>

#include "sim/core/signal_sink.h"
#include "sim/core/snapshot.h"

namespace gearsim::models {

/// How a plant's own torques meet the engine's step (docs/model.md, section 7a). Bullet's
/// multibody step is symplectic Euler: the speed first, then the angle from the new speed.
///   kSymplecticEuler: the torque from the state and input at the step's start; first order.
///   kLeapfrog: Bullet's speeds read as half-step values, so the torque is taken at the step's
///     start from the speed extrapolated there and the input averaged over the half steps on
///     either side; second order, at the same cost.
enum class StepScheme { kSymplecticEuler, kLeapfrog };

class Plant {
 public:
  virtual ~Plant() = default;
  /// Takes the controller's command, held until the next control step; clamps to hardware limits.
  virtual void ApplyCommand(std::span<const double> command) = 0;
  /// Integrates the plant's own ODEs over [time_s, time_s + dt_s) and pushes torques into Bullet.
  virtual void PreStep(double time_s, double dt_s) = 0;
  /// Exactly one physics-engine step of dt_s.
  virtual void StepPhysics(double dt_s) = 0;
  /// Reads the engine's state back; throws SimulationError on a non-finite state.
  virtual void PostStep(double time_s) = 0;
  /// Samples the sensors (called once per control step; may draw seeded noise).
  virtual void Measure(std::span<double> measurement) = 0;
  /// The state of the plant's reduced linear model, read from the simulation without a sensor
  /// (for "ideal full state" comparisons): servo [theta_l, w_l], maglev [h - h_eq, h', i - i_eq].
  virtual void TrueState(std::span<double> state) const = 0;
  virtual void Record(SignalSink& sink) const = 0;
  /// Adds the plant's shapes in their current poses (metres, y up) and the camera's focus.
  virtual void AddShapes(Snapshot& snapshot) const = 0;
};

/// Physics step k of a plant, over [k dt, (k + 1) dt): its own ODEs and forces (PreStep), one
/// engine step, the state read back (PostStep). Time is the integer count k times dt, so it never
/// drifts. The one place that orders the calls of a physics step.
void StepPlant(Plant& plant, long step, double dt_s);

/// Holds `command` (ApplyCommand) over physics steps first_step .. first_step + steps - 1.
void HoldCommand(Plant& plant, std::span<const double> command, long first_step, int steps,
                 double dt_s);

}  // namespace gearsim::models
