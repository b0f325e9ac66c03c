// The DC servo with its gear train (docs/model.md, section 1).

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "models/servo/servo_linear_model.h"
#include "models/servo/servo_plant.h"
#include "sim/core/errors.h"
#include "sim/scenario/loop_model.h"
#include "sim/scenario/plant_descriptor.h"
#include "sim/scenario/servo_loader.h"

namespace gearsim::sim {
namespace {

using models::Body;
using models::Mesh;

// The analytic model of docs/model.md section 1 in the load angle, measured by the potentiometer.
PlantDescription DescribeServo(const models::ServoParams& servo) {
  const models::ServoLinearModel m = models::LinearizeServo(servo);
  PlantDescription d;
  Eigen::Matrix2d a;
  a << 0.0, 1.0, 0.0, m.a_per_s;
  const Eigen::RowVector2d c(m.sensor_gain_V_per_rad, 0.0);
  d.state = {"theta_l (rad)", "w_l (rad/s)"};
  d.a = a;
  d.b = Eigen::Vector2d(0.0, m.b_rad_per_V_s2);
  d.c = c;
  d.model = {{m.numerator}, {m.denominator[0], m.denominator[1], m.denominator[2]}};
  d.model_key = "tf_rad_per_V";
  d.j_eq_kg_m2 = m.j_eq_kg_m2;
  d.sensors = {{"potentiometer", c}};
  return d;
}

// At rest after a warm-up at +1 V that closes every play on its driving flank, then perturbed
// along the rigid chain (all wheels by their ratios) and in the input, small enough that every
// mesh stays in contact (checked).
NumericProbe ProbeServo(const ScenarioConfig& config) {
  models::ServoParams params = config.servo();
  params.disturbance = {};
  params.sensor.noise_std_V = 0.0;
  params.load_kick = {};
  // The rigid chain is measured with every play closed: plastic flanks close it in the warm-up
  // (bouncing ones, e > 0, could still rattle at its end), and in contact e plays no part.
  // Compliant teeth likewise: their mesh's mode critically damped (zeta >= 1), or a light one
  // rings after the warm-up's impact and opens the contact once the step resolves it.
  for (Mesh mesh : {Mesh::kGearhead, Mesh::kMotorLoad, Mesh::kLoadSensor}) {
    models::MeshSpec& spec = params.train.mesh(mesh);
    spec.restitution = 0.0;
    spec.tooth_damping_ratio = std::max(spec.tooth_damping_ratio, 1.0);
  }
  constexpr double kBias_V = 1.0, kWarmUp_s = 0.03;
  const auto ratios = models::RatiosToLoad(params.train);
  const TimeConfig time = config.time;
  const int warm_steps = static_cast<int>(std::lround(kWarmUp_s / time.physics_step_s));
  NumericProbe probe;
  probe.make = [params, ratios, time, warm_steps](const Eigen::VectorXd& dx) {
    auto plant = std::make_unique<models::ServoPlant>(params);
    const double bias = kBias_V;
    models::HoldCommand(*plant, {&bias, 1}, 0, warm_steps, time.physics_step_s);
    // Along the rigid chain: every wheel moves by its ratio, so no gap changes. Read before any
    // is set: wheels on one link (gear_train.h) move together.
    std::array<std::array<double, 2>, 4> state{};
    for (std::size_t i = 0; i < ratios.size(); ++i) {
      const Body body = static_cast<Body>(i);
      state[i] = {plant->train().angle_rad(body), plant->train().speed_rad_s(body)};
    }
    for (std::size_t i = 0; i < ratios.size(); ++i) {
      plant->train().SetState(static_cast<Body>(i), state[i][0] + ratios[i] * dx[0],
                              state[i][1] + ratios[i] * dx[1]);
    }
    return plant;
  };
  probe.check = [train_params = params.train](const models::Plant& p) {
    const auto& train = dynamic_cast<const models::ServoPlant&>(p).train();
    for (Mesh mesh : {Mesh::kGearhead, Mesh::kMotorLoad, Mesh::kLoadSensor}) {
      // A mesh without play is a rigid ratio: it cannot open, whatever torque it carries (none,
      // once a heavily braked train runs at its steady speed).
      const models::MeshSpec& spec = train_params.mesh(mesh);
      if (spec.backlash_rad == 0.0 && spec.law != models::ContactLaw::kTeeth) continue;
      if (train.contact_state(mesh) == models::ContactState::kFree) {
        throw SimulationError(kWarmUp_s,
                              std::string(models::kMeshNames[static_cast<int>(mesh)]) + ".contact",
                              "the play opened during the numeric linearization");
      }
    }
  };
  probe.dx_size = Eigen::Vector2d(1e-3, 1e-2);
  probe.u0 = kBias_V;
  probe.du = 0.05;
  probe.start_step = warm_steps;
  probe.operating_point = fmt::format(
      "after {} s at +{} V from rest (every play closed on its driving flank, plastic), perturbed "
      "by "
      "1e-3 rad, 1e-2 rad/s along the rigid chain and +-0.05 V",
      kWarmUp_s, kBias_V);
  return probe;
}

class Servo final : public PlantDescriptor {
 public:
  const char* type() const override { return "servo"; }
  PlantKind kind() const override { return PlantKind::kServo; }
  LoopUnits units() const override { return {"rad", "deg", RadToDeg(1.0)}; }
  ControllerContext ReadSection(YamlMap& plant, const models::Disturbance& disturbance,
                                ScenarioConfig& config) const override {
    return ReadServoSection(plant, disturbance, config);
  }
  YAML::Node RecordSection(const ScenarioConfig& config) const override {
    return RecordServoSection(config);
  }
  void RecordSimulation(const ScenarioConfig& config, YAML::Node& simulation) const override {
    simulation["rigid_ratios"] = config.servo().train.merge_rigid_ratios ? "merged" : "rows";
  }
  std::unique_ptr<models::Plant> MakePlant(const ScenarioConfig& config) const override {
    return std::make_unique<models::ServoPlant>(config.servo());
  }
  int measurements() const override { return 1; }  // the potentiometer's volts
  // The loop compares angles in rad of load angle: the sensor volts over K_T.
  double LoopOutput(const ScenarioConfig& config,
                    std::span<const double> measurement) const override {
    return measurement[0] / config.servo().sensor.gain_V_per_rad;
  }
  const char* true_output_signal() const override { return "load_gear.angle_rad"; }
  const char* current_signal() const override { return "motor.current_A"; }
  const models::Disturbance& InputDisturbance(const ScenarioConfig& config) const override {
    return config.servo().disturbance;
  }
  std::optional<SensorTone> SensorToneOf(const ScenarioConfig&) const override {
    return std::nullopt;  // the potentiometer's noise is white only
  }
  double SensorQuantum(const ScenarioConfig& config) const override {
    const models::PotentiometerParams& s = config.servo().sensor;
    return s.adc_step_V() / std::abs(s.gain_V_per_rad);
  }
  controllers::StateSpace LoopModel(const ScenarioConfig& config) const override {
    return ServoLoopModel(config.servo());
  }
  PlantDescription Describe(const ScenarioConfig& config) const override {
    return DescribeServo(config.servo());
  }
  NumericProbe Probe(const ScenarioConfig& config) const override { return ProbeServo(config); }
  std::vector<PlotPanel> PlotPanels(const ScenarioConfig& config) const override {
    const double limit = config.servo().amplifier_limit_V;
    return {PlotPanel::Response("load angle"), PlotPanel::Command(-limit, limit, 0.0),
            PlotPanel::Signal("motor current", "current (A)", "motor.current_A")};
  }
  double lowest_frequency_rad_s() const override { return 1e-2; }
  bool has_gear_train() const override { return true; }
  const models::GearTrainParams* GearTrain(const ScenarioConfig& config) const override {
    return &config.servo().train;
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
