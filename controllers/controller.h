#pragma once
// The interface every controller implements: pure computation once per control period, no I/O,
// no physics engine, no files.

#include <cstddef>
#include <span>

#include "sim/core/signal_sink.h"

namespace gearsim::controllers {

/// Sizes of the vectors a controller exchanges with the loop.
struct Dimensions {
  std::size_t references = 1;
  std::size_t measurements = 1;
  std::size_t commands = 1;
};

/// Discrete-time controller: called once per control period, never per physics substep. SI.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual Dimensions dims() const = 0;

  /// Computes `command` for the period [time_s, time_s + dt_s); the command is held for it.
  /// @pre dt_s > 0 and each span has the size given by dims().
  virtual void Update(double time_s, double dt_s, std::span<const double> reference,
                      std::span<const double> measurement, std::span<double> command) = 0;

  /// Clears integrators and filter memory; keeps the parameters.
  virtual void Reset() = 0;

  /// Internal signals of the last Update (e.g. the unsaturated command), for the recorder.
  virtual void Record(SignalSink& sink) const = 0;
};

}  // namespace gearsim::controllers
