#pragma once
// Something the simulator can drive, sense and record. Bullet stays behind this interface.

#include <span>
#include <string>
#include <vector>

#include "sim/core/signal_sink.h"
#include "sim/core/snapshot.h"

namespace gearsim::models {

/// Something that happened to the plant, for the run's report ("ball hit the floor").
struct PlantEvent {
  double time_s = 0.0;
  std::string what;
};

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
  /// What happened so far, in time order; none for a plant without events.
  virtual std::span<const PlantEvent> events() const { return {}; }
};

/// Physics step k of a plant, over [k dt, (k + 1) dt): its own ODEs and forces (PreStep), one
/// engine step, the state read back (PostStep). Time is the integer count k times dt, so it never
/// drifts. The one place that orders the calls of a physics step.
void StepPlant(Plant& plant, long step, double dt_s);

/// Holds `command` (ApplyCommand) over physics steps first_step .. first_step + steps - 1.
void HoldCommand(Plant& plant, std::span<const double> command, long first_step, int steps,
                 double dt_s);

}  // namespace gearsim::models
