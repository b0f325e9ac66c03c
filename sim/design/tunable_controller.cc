#include "sim/design/tunable_controller.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>

#include "controllers/linear_analysis.h"
#include "sim/core/errors.h"
#include "sim/core/units.h"
#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

void Demand(bool ok, const std::string& problem) {
  if (!ok) throw ConfigError("TuneRequest", "structure", problem);
}

// A block's time-constant form K prod(1 + s/z) / (s^n prod(1 + s/p)) read back from num/den.
struct Corners {
  double gain = 0.0;
  std::vector<double> zeros, poles;  // corner frequencies, rad/s, ascending
  int integrators = 0;
  int scene_zeros = 1 << 20, scene_poles = 1 << 20;  // how many of them the scene has
};

std::vector<double> CornersOf(const controllers::Polynomial& p, const std::string& block,
                              const char* what, int* at_origin) {
  std::vector<double> corners;
  const controllers::Polynomial trimmed = controllers::Trimmed(p);
  for (const std::complex<double> root : controllers::Roots(trimmed)) {
    const double size = std::abs(root);
    if (at_origin && size < 1e-9) {
      ++*at_origin;
      continue;
    }
    // A repeated corner comes back from the companion matrix split by about sqrt(eps).
    Demand(std::abs(root.imag()) <= 1e-6 * size && root.real() < 0.0,
           fmt::format("{}'s {} {:.6g}{:+.6g}j is not a real corner in the left half plane; the "
                       "tuner searches real zeros and poles",
                       block, what, root.real(), root.imag()));
    corners.push_back(-root.real());
  }
  std::sort(corners.begin(), corners.end());
  return corners;
}

Corners CornersOf(const controllers::TransferFunction& tf, const std::string& block) {
  Corners c;
  c.zeros = CornersOf(tf.num, block, "zero", nullptr);
  c.poles = CornersOf(tf.den, block, "pole", &c.integrators);
  const controllers::Polynomial num = controllers::Trimmed(tf.num);
  const controllers::Polynomial den = controllers::Trimmed(tf.den);
  // s^n H(s) at s -> 0: the constant term of num over den's coefficient of s^n.
  c.gain = num.back() / den[den.size() - 1 - c.integrators];
  return c;
}

std::string Exact(double value) { return fmt::format("{}", value); }

YAML::Node FlowList(const std::vector<double>& values) {
  YAML::Node list(YAML::NodeType::Sequence);
  list.SetStyle(YAML::EmitterStyle::Flow);
  for (double v : values) list.push_back(Exact(v));
  return list;
}

std::string Plural(int n, const char* one) {
  return fmt::format("{} {}{}", n, one, n == 1 ? "" : "s");
}

}  // namespace

TunableController::TunableController(const ScenarioConfig& base, const std::string& text,
                                     double span_decades)
    : base_(base) {
  Demand(span_decades > 0.0 && span_decades <= 6.0,
         fmt::format("the search span must be in (0, 6] decades, got {}", span_decades));
  span_ = std::pow(10.0, span_decades);
  w_max_ = kPi / base.time.control_period_s;
  w_min_ = 10.0 * DescriptorOf(base).lowest_frequency_rad_s();
  if (DescriptorOf(base.controller).Pid(base.controller)) {
    SetUpPid(text.empty() ? "pid" : text);
    return;
  }
  Demand(base.controller.kind == ControllerConfig::Kind::kCascade,
         "the tuner takes a PID or a cascade scene (controller.type pid or cascade)");
  SetUpCascade(text);
}

std::vector<std::string> StructureLadder(const ScenarioConfig& base, double span_decades) {
  const TunableController scene(base, "", span_decades);
  if (base.controller.kind != ControllerConfig::Kind::kCascade) return {""};
  int z1 = 0, p1 = 0, z2 = 0, p2 = 0;
  for (const TunedParameter& p : scene.parameters()) {
    z1 += p.name.rfind("inner.zeros", 0) == 0;
    p1 += p.name.rfind("inner.poles", 0) == 0;
    z2 += p.name.rfind("outer.zeros", 0) == 0;
    p2 += p.name.rfind("outer.poles", 0) == 0;
  }
  // (added zeros, added poles) on C1 and on C2, by the parameters they add.
  const int steps[][4] = {{0, 1, 0, 0}, {0, 0, 0, 1}, {1, 1, 0, 0}, {0, 0, 1, 1}, {0, 2, 0, 0},
                          {0, 1, 0, 1}, {0, 0, 0, 2}, {1, 2, 0, 0}, {0, 3, 0, 0}, {1, 1, 0, 1}};
  std::vector<std::string> ladder = {""};
  for (const auto& s : steps) {
    if (p1 + s[1] > 6 || p2 + s[3] > 6) continue;
    ladder.push_back(
        fmt::format("cascade:{}/{},{}/{}", z1 + s[0], p1 + s[1], z2 + s[2], p2 + s[3]));
  }
  return ladder;
}

int TunableController::Add(std::string name, std::string meaning, double start, double low,
                           double high) {
  parameters_.push_back(
      {std::move(name), std::move(meaning), std::clamp(start, low, high), low, high});
  return static_cast<int>(parameters_.size()) - 1;
}

int TunableController::AddGain(const std::string& name, const std::string& meaning, double start) {
  return Add(name, meaning, start, start / span_, start * span_);
}

void TunableController::SetUpPid(const std::string& shape) {
  const controllers::PidParams& p = base_.controller.pid;
  Demand(shape == "pid" || shape == "pi" || shape == "pd" || shape == "p",
         fmt::format("a PID scene takes pid, pi, pd or p, got '{}'", shape));
  const LoopUnits units = UnitsOf(base_.plant);
  // A term the scene leaves at 0 starts where the textbook puts it relative to kp.
  const double kp = p.kp > 0.0 ? p.kp : 1.0;
  kp_ = AddGain("kp", fmt::format("proportional gain (V/{})", units.si), kp);
  if (shape == "pid" || shape == "pi") {
    ki_ = AddGain("ki", fmt::format("integral gain (V/({} s))", units.si),
                  p.ki > 0.0 ? p.ki : kp * 10.0);
  }
  if (shape == "pid" || shape == "pd") {
    kd_ = AddGain("kd", fmt::format("derivative gain (V s/{})", units.si),
                  p.kd > 0.0 ? p.kd : kp * 0.01);
    const double tau =
        p.derivative_filter_s > 0.0 ? p.derivative_filter_s : 2.0 * base_.time.control_period_s;
    tau_ = Add("derivative_filter_s", "tau_L, the D term's filter (s)", tau,
               0.6 * base_.time.control_period_s, 1.0);
  }
  if (p.anti_windup == controllers::AntiWindup::kBackCalculation && ki_ >= 0) {
    const double ka = p.back_calculation_gain > 0.0 ? p.back_calculation_gain : 1.0 / kp;
    ka_ = AddGain("back_calculation_gain", "Ka, the anti-windup's back-calculation gain", ka);
  }
  description_ =
      fmt::format("{} (kp{}{}{}{})", shape, ki_ >= 0 ? ", ki" : "", kd_ >= 0 ? ", kd, tau_L" : "",
                  ka_ >= 0 ? ", Ka" : "", ", the scene's difference rules and limits");
}

void TunableController::SetUpCascade(const std::string& text) {
  Corners c1 = CornersOf(base_.controller.inner, "C1 (controller.inner)");
  Corners c2 = CornersOf(base_.controller.outer, "C2 (controller.outer)");
  if (!text.empty() && text != "cascade") {
    int z1 = 0, p1 = 0, z2 = 0, p2 = 0;
    char tail = 0;
    const int read = std::sscanf(text.c_str(), "cascade:%d/%d,%d/%d%c", &z1, &p1, &z2, &p2, &tail);
    Demand(read == 4 && z1 >= 0 && p1 >= 0 && z2 >= 0 && p2 >= 0 && z1 <= 6 && p1 <= 6 && z2 <= 6 &&
               p2 <= 6,
           fmt::format("a cascade scene takes cascade or cascade:Z1/P1,Z2/P2 (zeros and poles of "
                       "C1 and C2, each 0..6), got '{}'",
                       text));
    auto resize = [&](Corners& c, int zeros, int poles, const char* block) {
      c.scene_zeros = std::min<int>(zeros, static_cast<int>(c.zeros.size()));
      c.scene_poles = std::min<int>(poles, static_cast<int>(c.poles.size()));
      const double lowest = c.zeros.empty() ? w_min_ : c.zeros.front();
      c.zeros.resize(zeros, lowest);
      c.poles.resize(poles, 0.3 * w_max_);
      Demand(zeros <= poles + c.integrators,
             fmt::format("{} with {} and {} would be improper", block, Plural(zeros, "zero"),
                         Plural(poles + c.integrators, "pole")));
    };
    resize(c1, z1, p1, "C1");
    resize(c2, z2, p2, "C2");
  }
  auto add_block = [&](Block& block, const Corners& c, const std::string& key,
                       const std::string& label) {
    block.gain_sign = c.gain < 0.0 ? -1.0 : 1.0;
    block.zeros = static_cast<int>(c.zeros.size());
    block.poles = static_cast<int>(c.poles.size());
    block.integrators = c.integrators;
    block.first = AddGain(key + ".gain", label + "'s gain (magnitude; its sign is the scene's)",
                          std::abs(c.gain));
    for (std::size_t i = 0; i < c.zeros.size(); ++i) {
      Add(fmt::format("{}.zeros_rad_s[{}]", key, i), label + "'s zero corner (rad/s)", c.zeros[i],
          w_min_, w_max_);
      parameters_.back().added = static_cast<int>(i) >= c.scene_zeros;
    }
    for (std::size_t i = 0; i < c.poles.size(); ++i) {
      Add(fmt::format("{}.poles_rad_s[{}]", key, i), label + "'s pole corner (rad/s)", c.poles[i],
          w_min_, w_max_);
      parameters_.back().added = static_cast<int>(i) >= c.scene_poles;
    }
  };
  Demand(c1.gain != 0.0 && c2.gain != 0.0, "a cascade block with zero gain has nothing to tune");
  add_block(inner_, c1, "inner", "C1");
  add_block(outer_, c2, "outer", "C2");
  description_ =
      fmt::format("cascade: C1 {} / {}{}, C2 {} / {} / {}", Plural(inner_.zeros, "zero"),
                  Plural(inner_.poles, "pole"),
                  inner_.integrators ? " / " + Plural(inner_.integrators, "integrator") : "",
                  Plural(outer_.zeros, "zero"), Plural(outer_.integrators, "integrator"),
                  Plural(outer_.poles, "pole"));
}

std::vector<double> TunableController::start() const {
  std::vector<double> values;
  for (const TunedParameter& p : parameters_) values.push_back(p.start);
  return values;
}

controllers::TransferFunction TunableController::BlockOf(const Block& block,
                                                         std::span<const double> values) const {
  const std::vector<double> zeros(values.begin() + block.first + 1,
                                  values.begin() + block.first + 1 + block.zeros);
  const std::vector<double> poles(values.begin() + block.first + 1 + block.zeros,
                                  values.begin() + block.first + 1 + block.zeros + block.poles);
  return controllers::TransferFunction::FromTimeConstants(block.gain_sign * values[block.first],
                                                          zeros, block.integrators, poles);
}

ScenarioConfig TunableController::Apply(std::span<const double> values) const {
  ScenarioConfig config = base_;
  ControllerConfig& c = config.controller;
  if (tunes_pid()) {
    c.pid.kp = values[kp_];
    c.pid.ki = ki_ >= 0 ? values[ki_] : 0.0;
    c.pid.kd = kd_ >= 0 ? values[kd_] : 0.0;
    if (tau_ >= 0) c.pid.derivative_filter_s = values[tau_];
    if (ka_ >= 0) c.pid.back_calculation_gain = values[ka_];
    return config;
  }
  c.inner = BlockOf(inner_, values);
  c.outer = BlockOf(outer_, values);
  return config;
}

YAML::Node TunableController::BlockNode(const Block& block, std::span<const double> values) const {
  YAML::Node node(YAML::NodeType::Map);
  node.SetStyle(YAML::EmitterStyle::Flow);
  node["gain"] = Exact(block.gain_sign * values[block.first]);
  node["zeros_rad_s"] = FlowList(std::vector<double>(
      values.begin() + block.first + 1, values.begin() + block.first + 1 + block.zeros));
  if (block.integrators) node["integrators"] = block.integrators;
  node["poles_rad_s"] =
      FlowList(std::vector<double>(values.begin() + block.first + 1 + block.zeros,
                                   values.begin() + block.first + 1 + block.zeros + block.poles));
  return node;
}

YAML::Node TunableController::SceneNode(std::span<const double> values) const {
  YAML::Node controller = YAML::Clone((*base_.resolved_tree)["controller"]);
  if (tunes_pid()) {
    const ScenarioConfig tuned = Apply(values);
    const controllers::PidParams& p = tuned.controller.pid;
    controller["kp"] = Exact(p.kp);
    controller["ki"] = Exact(p.ki);
    controller["kd"] = Exact(p.kd);
    if (tau_ >= 0) controller["derivative_filter_s"] = Exact(p.derivative_filter_s);
    if (ka_ >= 0) controller["back_calculation_gain"] = Exact(p.back_calculation_gain);
    return controller;
  }
  controller["inner"] = BlockNode(inner_, values);
  controller["outer"] = BlockNode(outer_, values);
  return controller;
}

}  // namespace gearsim::sim
