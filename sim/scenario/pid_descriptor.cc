// The PID: u = kp e + ki integral(e) + kd de/dt (filtered), e = r - y, with anti-windup and the
// difference rules of docs/model.md section 4.

#include <stdexcept>

#include "controllers/pid.h"
#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/record_values.h"

namespace gearsim::sim {
namespace {

using controllers::StateSpace;

// The PID's difference rules by their scenario names (the record writes them back).
const std::vector<std::string> kDifferenceRules = {"forward_euler", "backward_euler", "tustin"};

controllers::DifferenceRule DifferenceRuleOf(const std::string& name) {
  return name == "forward_euler"    ? controllers::DifferenceRule::kForwardEuler
         : name == "backward_euler" ? controllers::DifferenceRule::kBackwardEuler
                                    : controllers::DifferenceRule::kTustin;
}

// L = C P. With derivative_filter_s = 0 the derivative is ideal and C has no realization, but L
// does, P being strictly proper: L = (kp + ki/s) P + kd s P, and s P = (A, B, C A, C B) since
// y' = C x' when D = 0.
StateSpace OpenLoop(const controllers::PidParams& pid, const StateSpace& plant) {
  if (pid.derivative_filter_s > 0.0 || pid.kd == 0.0) {
    return controllers::Series(controllers::Realize(controllers::PidTransferFunction(pid)), plant);
  }
  if (plant.d.norm() != 0.0) {
    throw std::invalid_argument("an ideal derivative on a plant with direct feedthrough");
  }
  controllers::PidParams pi = pid;
  pi.kd = 0.0;
  const StateSpace rate{plant.a, plant.b, pid.kd * plant.c * plant.a, pid.kd * plant.c * plant.b};
  return controllers::Parallel(
      controllers::Series(controllers::Realize(controllers::PidTransferFunction(pi)), plant), rate);
}

class PidKind final : public ControllerDescriptor {
 public:
  std::span<const char* const> types() const override {
    static const char* const names[] = {"pid"};
    return names;
  }
  ControllerConfig::Kind kind() const override { return ControllerConfig::Kind::kPid; }

  void Read(YamlMap& map, const std::string&, const ControllerContext& context,
            ControllerConfig& c) const override {
    c.kind = kind();
    controllers::PidParams& pid = c.pid;
    // Gains in V per loop unit (rad or m): a bench's amplifier saturates long before 1e8 V/unit.
    pid.kp = map.Number("kp", std::nullopt, map.Range("kp"));
    pid.ki = map.Number("ki", 0.0, map.Range("ki"));
    pid.kd = map.Number("kd", 0.0, map.Range("kd"));
    pid.derivative_filter_s =
        map.Number("derivative_filter_s", 0.0, map.Range("derivative_filter_s"));
    const std::string aw =
        map.Choice("anti_windup", {"back_calculation", "clamp", "none"}, "back_calculation");
    pid.anti_windup = aw == "none"    ? controllers::AntiWindup::kNone
                      : aw == "clamp" ? controllers::AntiWindup::kClamp
                                      : controllers::AntiWindup::kBackCalculation;
    pid.back_calculation_gain =
        map.Number("back_calculation_gain", 0.0, map.Range("back_calculation_gain"));
    pid.integrator = DifferenceRuleOf(
        map.Choice("integrator_discretization", kDifferenceRules, "forward_euler"));
    pid.derivative = DifferenceRuleOf(
        map.Choice("derivative_discretization", kDifferenceRules, "backward_euler"));
    pid.command_min = context.command_min;
    pid.command_max = context.command_max;
    ValidateAt(map, [&] { pid.Validate(context.control_period_s); });
  }

  YAML::Node Record(const ControllerConfig& c) const override {
    using record::Number;
    YAML::Node n;
    n["type"] = "pid";
    n["kp"] = Number(c.pid.kp);
    n["ki"] = Number(c.pid.ki);
    n["kd"] = Number(c.pid.kd);
    n["derivative_filter_s"] = Number(c.pid.derivative_filter_s);
    n["anti_windup"] = record::AntiWindupName(c.pid.anti_windup);
    n["back_calculation_gain"] = Number(c.pid.back_calculation_gain);
    n["integrator_discretization"] = controllers::DifferenceRuleName(c.pid.integrator);
    n["derivative_discretization"] = controllers::DifferenceRuleName(c.pid.derivative);
    return n;
  }

  std::unique_ptr<controllers::Controller> Make(const ControllerConfig& c, double) const override {
    return std::make_unique<controllers::Pid>(c.pid);
  }
  CommandRange Limits(const ControllerConfig& c) const override {
    return {c.pid.command_min, c.pid.command_max};
  }
  void ScaleGains(ControllerConfig& c, double g) const override {
    c.pid.kp *= g;
    c.pid.ki *= g;
    c.pid.kd *= g;
  }

  std::vector<controllers::TransferFunction> Blocks(const ControllerConfig& c) const override {
    return {controllers::PidTransferFunction(c.pid)};
  }
  LinearController Linear(const ControllerConfig& c, const StateSpace& plant,
                          double period_s) const override {
    LinearController l;
    l.open_loop = OpenLoop(c.pid, plant);
    l.from_minus_y = controllers::DiscretePidModel(c.pid, period_s);
    l.b_r = l.from_minus_y.b;  // it acts on e = r - y
    l.d_r = l.from_minus_y.d;
    return l;
  }
  std::optional<StateSpace> AtRest(const ControllerConfig& c, double period_s) const override {
    StateSpace k = controllers::DiscretePidModel(c.pid, period_s);
    k.b = -k.b;  // e = r - y with r = 0
    k.d = -k.d;
    return k;
  }
  const controllers::PidParams* Pid(const ControllerConfig& c) const override { return &c.pid; }
};

}  // namespace

const ControllerDescriptor& PidDescriptor() {
  static const PidKind descriptor;
  return descriptor;
}

}  // namespace gearsim::sim
