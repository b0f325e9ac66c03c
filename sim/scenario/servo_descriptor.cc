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
  PlantKind kind() const override { return PlantKind::kServo; }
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
  bool has_gear_train() const override { return true; }
  const models::GearTrainParams* GearTrain(const ScenarioConfig& config) const override {
    return &config.servo.train;
  }
  bool takes_sensor_tones() const override { return false; }  // its noise is white only
  // Ten turns of the load gear (its potentiometer reads less than one).
  double loop_limit() const override { return 3600.0; }
  const char* loop_quantity() const override { return "an angle"; }
  std::optional<double> ReadLoopQuantity(YamlMap& map, const std::string& base,
                                         const Bounds& edge_bounds) const override {
    return map.Angle(base, edge_bounds);
  }
  // Second order; the motor torque depends on the speed, which leapfrog takes at the midpoint.
  const char* default_step_scheme() const override { return "leapfrog"; }
  bool runs_leapfrog() const override { return true; }
};

}  // namespace

const PlantDescriptor& ServoDescriptor() {
  static const Servo servo;
  return servo;
}

}  // namespace gearsim::sim
