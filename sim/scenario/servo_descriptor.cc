// The DC servo with its gear train (docs/model.md, section 1).

#include <cmath>

#include "models/servo_plant.h"
#include "sim/scenario/loop_model.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

class Servo final : public PlantDescriptor {
 public:
  const char* type() const override { return "servo"; }
  LoopUnits units() const override { return {"rad", "deg", RadToDeg(1.0)}; }
  std::unique_ptr<models::Plant> MakePlant(const ScenarioConfig& config) const override {
    return std::make_unique<models::ServoPlant>(config.servo);
  }
  int measurements() const override { return 1; }  // the potentiometer's volts
  // The loop compares angles in rad of load angle: the sensor volts over K_T.
  double LoopOutput(const ScenarioConfig& config,
                    std::span<const double> measurement) const override {
    return measurement[0] / config.servo.sensor.gain_V_per_rad;
  }
  const char* true_output_signal() const override { return "load_gear.angle_rad"; }
  const char* current_signal() const override { return "motor.current_A"; }
  const models::Disturbance& InputDisturbance(const ScenarioConfig& config) const override {
    return config.servo.disturbance;
  }
  std::optional<SensorTone> SensorToneOf(const ScenarioConfig&) const override {
    return std::nullopt;  // the potentiometer's noise is white only
  }
  double SensorQuantum(const ScenarioConfig& config) const override {
    const models::PotentiometerParams& s = config.servo.sensor;
    return s.adc_step_V() / std::abs(s.gain_V_per_rad);
  }
  controllers::StateSpace LoopModel(const ScenarioConfig& config) const override {
    return ServoLoopModel(config.servo);
  }
  double lowest_frequency_rad_s() const override { return 1e-2; }
};

}  // namespace

const PlantDescriptor& ServoDescriptor() {
  static const Servo servo;
  return servo;
}

}  // namespace gearsim::sim
