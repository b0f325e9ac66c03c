// The magnetically levitated ball (docs/model.md, section 2).

#include "models/maglev_ball.h"
#include "sim/scenario/loop_model.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

class Maglev final : public PlantDescriptor {
 public:
  const char* type() const override { return "maglev"; }
  PlantKind kind() const override { return PlantKind::kMaglev; }
  LoopUnits units() const override { return {"m", "mm", MToMm(1.0)}; }
  std::unique_ptr<models::Plant> MakePlant(const ScenarioConfig& config) const override {
    return std::make_unique<models::MaglevBall>(config.maglev);
  }
  int measurements() const override { return 2; }  // gap and current deviations
  double LoopOutput(const ScenarioConfig&, std::span<const double> measurement) const override {
    return measurement[0];  // h - h_eq, as the gap sensor reads it
  }
  const char* true_output_signal() const override { return "ball.gap_m"; }
  const char* current_signal() const override { return "coil.current_A"; }
  const models::Disturbance& InputDisturbance(const ScenarioConfig& config) const override {
    return config.maglev.disturbance;
  }
  std::optional<SensorTone> SensorToneOf(const ScenarioConfig& config) const override {
    const models::PositionNoiseParams& noise = config.maglev.sensor_noise;
    if (noise.kind != models::PositionNoiseParams::Kind::kSine || !(noise.level_m > 0.0)) {
      return std::nullopt;
    }
    return SensorTone{noise.frequency_Hz, noise.level_m};
  }
  double SensorQuantum(const ScenarioConfig&) const override { return 0.0; }
  controllers::StateSpace LoopModel(const ScenarioConfig& config) const override {
    return MaglevLoopModel(config.maglev);
  }
  double lowest_frequency_rad_s() const override { return 1e-1; }
  bool has_gear_train() const override { return false; }
  const models::GearTrainParams* GearTrain(const ScenarioConfig&) const override { return nullptr; }
  bool takes_sensor_tones() const override { return true; }
  // The longest floor gap.
  double loop_limit() const override { return 5000.0; }
  const char* loop_quantity() const override { return "a length"; }
  std::optional<double> ReadLoopQuantity(YamlMap& map, const std::string& base,
                                         const Bounds& edge_bounds) const override {
    return map.Length(base, edge_bounds);
  }
  // Bullet's own scheme only: leapfrog is the servo's (its motor torque depends on the speed).
  const char* default_step_scheme() const override { return "symplectic_euler"; }
  bool runs_leapfrog() const override { return false; }
};

}  // namespace

const PlantDescriptor& MaglevDescriptor() {
  static const Maglev maglev;
  return maglev;
}

}  // namespace gearsim::sim
