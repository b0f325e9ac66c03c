#pragma once
// What differs between the plants, said once per plant: its Bullet model, its sensor and loop
// units, what the metrics read from its record, its disturbance and sensor tone, and its linear
// model. The simulator, the metrics, the analysis and the video ask the descriptor instead of
// switching on the plant type. A new plant is a new descriptor file (servo_descriptor.cc,
// maglev_descriptor.cc), its parameters in ScenarioConfig and its section of the loader.

#include <memory>
#include <optional>
#include <span>

#include "controllers/transfer_function.h"
#include "models/disturbance.h"
#include "models/plant.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// A sinusoidal sensor noise the scene injects, in the loop's SI unit.
struct SensorTone {
  double frequency_Hz = 0.0;
  double amplitude = 0.0;
};

class PlantDescriptor {
 public:
  virtual ~PlantDescriptor() = default;
  /// The value of plant.type.
  virtual const char* type() const = 0;
  virtual LoopUnits units() const = 0;

  /// A fresh plant in its own Bullet world, at the scene's initial state.
  virtual std::unique_ptr<models::Plant> MakePlant(const ScenarioConfig& config) const = 0;
  /// Size of Plant::Measure's output.
  virtual int measurements() const = 0;
  /// The loop's output y (loop SI unit) from a sample of the sensors.
  virtual double LoopOutput(const ScenarioConfig& config,
                            std::span<const double> measurement) const = 0;

  /// The recorded signal of the true output (tone attenuation is measured on it) and of the
  /// current (the peak-current metric).
  virtual const char* true_output_signal() const = 0;
  virtual const char* current_signal() const = 0;

  virtual const models::Disturbance& InputDisturbance(const ScenarioConfig& config) const = 0;
  /// The scene's sine sensor noise, if it injects one.
  virtual std::optional<SensorTone> SensorToneOf(const ScenarioConfig& config) const = 0;
  /// The smallest step the loop's measurement can make, in the loop's SI unit (an ADC's least
  /// significant bit); 0 for a continuous one.
  virtual double SensorQuantum(const ScenarioConfig& config) const = 0;

  /// The simulated plant's linear model in loop units (x, u in V, y the loop output; D = 0).
  virtual controllers::StateSpace LoopModel(const ScenarioConfig& config) const = 0;
  /// Lowest frequency (rad/s) of margins, Bode tables and sampled-loop scans: below the plant's
  /// slowest dynamics, above where the integrators make the scan meaningless.
  virtual double lowest_frequency_rad_s() const = 0;
};

const PlantDescriptor& DescriptorOf(PlantKind plant);
inline const PlantDescriptor& DescriptorOf(const ScenarioConfig& config) {
  return DescriptorOf(config.plant);
}

/// Each plant's descriptor, in its own file.
const PlantDescriptor& ServoDescriptor();
const PlantDescriptor& MaglevDescriptor();

}  // namespace gearsim::sim
