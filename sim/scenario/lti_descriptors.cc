// The linear controllers given as transfer functions: one block on e = r - y, or a cascade
// v = inner(outer(r - y) - y); each block discretized by Tustin or zero-order hold at the control
// period, the command clamped (docs/model.md section 4).

#include <fmt/format.h>

#include <stdexcept>

#include "controllers/lti_controller.h"
#include "sim/core/units.h"
#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/record_values.h"

namespace gearsim::sim {
namespace {

using controllers::StateSpace;
using controllers::TransferFunction;

// One transfer function: `num`/`den` (highest power first), or `zeros`/`poles`/`gain` (real
// roots), or the time-constant form `gain`, `zeros_rad_s`, `integrators`, `poles_rad_s`.
// `validate` false for a factor of a series list: only the product must be proper.
TransferFunction ReadTransferFunction(YamlMap map, bool validate = true) {
  TransferFunction tf;
  const bool polynomial = map.Has("num") || map.Has("den");
  const bool roots = map.Has("zeros") || map.Has("poles");
  // `gain` alone is the time-constant form without corners: a pure gain.
  const bool corners = map.Has("zeros_rad_s") || map.Has("poles_rad_s") || map.Has("integrators") ||
                       (map.Has("gain") && !polynomial && !roots);
  if (polynomial + roots + corners > 1) {
    map.Fail(
        "num",
        "give one form: num/den, zeros/poles/gain, or gain/zeros_rad_s/integrators/poles_rad_s");
  }
  if (roots) {
    std::vector<std::complex<double>> zeros, poles;
    for (double z : map.NumberList("zeros", true)) zeros.emplace_back(z, 0.0);
    for (double p : map.NumberList("poles", true)) poles.emplace_back(p, 0.0);
    tf = TransferFunction::FromZerosPolesGain(zeros, poles,
                                              map.Number("gain", 1.0, map.Range("gain")));
  } else if (corners) {
    const double gain = map.Number("gain", 1.0, map.Range("gain"));
    const int integrators = map.Integer("integrators", 0, map.Range("integrators"));
    const auto zeros = map.NumberList("zeros_rad_s", true);
    const auto poles = map.NumberList("poles_rad_s", true);
    ValidateAt(map,
               [&] { tf = TransferFunction::FromTimeConstants(gain, zeros, integrators, poles); });
  } else {
    tf.num = map.NumberList("num", false);
    tf.den = map.NumberList("den", false);
  }
  // The unused forms' keys are known keys too.
  for (const char* key :
       {"num", "den", "zeros", "poles", "gain", "zeros_rad_s", "poles_rad_s", "integrators"}) {
    if (!map.Has(key)) map.NumberList(key, true);
  }
  if (validate) ValidateAt(map, [&] { tf.Validate(); });
  map.Finish();
  return tf;
}

// A block, or a list of blocks in series (their product).
TransferFunction ReadBlock(YamlMap& map, const std::string& key) {
  if (!map.IsList(key)) return ReadTransferFunction(map.Map(key));
  TransferFunction product{{1.0}, {1.0}};
  std::vector<YamlMap> blocks = map.MapList(key);
  if (blocks.empty()) map.Fail(key, "an empty series list; give at least one block");
  for (YamlMap& block : blocks) product = product * ReadTransferFunction(block, false);
  try {
    product.Validate();
  } catch (const std::invalid_argument& error) {
    map.Fail(key, std::string("the series product: ") + error.what());
  }
  return product;
}

// What both kinds share: the discretization, the anti-windup and the command's clamp.
class LtiKind : public ControllerDescriptor {
 public:
  void Read(YamlMap& map, const std::string&, const ControllerContext& context,
            ControllerConfig& c) const override {
    c.kind = kind();
    ReadBlocks(map, c);
    const std::string method = map.Choice("discretization", {"tustin", "zoh"}, "tustin");
    c.discretization.method =
        method == "zoh" ? controllers::Discretization::kZoh : controllers::Discretization::kTustin;
    // In Hz, or rad/s (the recorded scenario's key). tan(w T / 2) / w is infinite at Nyquist.
    if (map.Has("prewarp_Hz") && map.Has("prewarp_rad_s")) {
      map.Fail("prewarp_rad_s", "give either prewarp_Hz or prewarp_rad_s, not both");
    }
    const double nyquist_Hz = 0.5 / context.control_period_s;
    c.discretization.prewarp_rad_s =
        map.Has("prewarp_rad_s")
            ? map.Number("prewarp_rad_s", std::nullopt, FromBelow(0.0, 2.0 * kPi * nyquist_Hz))
            : 2.0 * kPi * map.Number("prewarp_Hz", 0.0, FromBelow(0.0, nyquist_Hz));
    map.Number("prewarp_rad_s", 0.0);  // known key
    c.limits = ReadClampedRange(map, context);
  }
  YAML::Node Record(const ControllerConfig& c) const override {
    YAML::Node n;
    n["type"] = types()[0];
    RecordBlocks(c, n);
    n["discretization"] =
        c.discretization.method == controllers::Discretization::kZoh ? "zoh" : "tustin";
    n["prewarp_rad_s"] = record::Number(c.discretization.prewarp_rad_s);
    n["anti_windup"] = record::AntiWindupName(c.limits.anti_windup);
    return n;
  }
  CommandRange Limits(const ControllerConfig& c) const override {
    return {c.limits.min, c.limits.max};
  }
  std::optional<StateSpace> AtRest(const ControllerConfig&, double) const override {
    return std::nullopt;
  }

 protected:
  virtual void ReadBlocks(YamlMap& map, ControllerConfig& c) const = 0;
  virtual void RecordBlocks(const ControllerConfig& c, YAML::Node& n) const = 0;
};

class TransferFunctionKind final : public LtiKind {
 public:
  std::span<const char* const> types() const override {
    static const char* const names[] = {"transfer_function"};
    return names;
  }
  ControllerConfig::Kind kind() const override { return ControllerConfig::Kind::kTransferFunction; }
  std::unique_ptr<controllers::Controller> Make(const ControllerConfig& c,
                                                double period_s) const override {
    return std::make_unique<controllers::LtiController>(c.transfer_function, period_s,
                                                        c.discretization, c.limits);
  }
  void ScaleGains(ControllerConfig& c, double g) const override {
    for (double& coefficient : c.transfer_function.num) coefficient *= g;
  }
  std::vector<TransferFunction> Blocks(const ControllerConfig& c) const override {
    return {c.transfer_function};
  }
  LinearController Linear(const ControllerConfig& c, const StateSpace& plant,
                          double period_s) const override {
    const StateSpace continuous = controllers::Realize(c.transfer_function);
    LinearController l;
    l.open_loop = controllers::Series(continuous, plant);
    l.from_minus_y = controllers::Discretize(continuous, period_s, c.discretization);
    l.b_r = l.from_minus_y.b;  // it acts on e = r - y
    l.d_r = l.from_minus_y.d;
    return l;
  }

 private:
  void ReadBlocks(YamlMap& map, ControllerConfig& c) const override {
    c.transfer_function = ReadBlock(map, "tf");
  }
  void RecordBlocks(const ControllerConfig& c, YAML::Node& n) const override {
    n["tf"] = record::Block(c.transfer_function);
  }
};

// 1 + H: the same model with D + 1.
StateSpace PlusOne(StateSpace s) {
  s.d(0, 0) += 1.0;
  return s;
}

class CascadeKind final : public LtiKind {
 public:
  std::span<const char* const> types() const override {
    static const char* const names[] = {"cascade"};
    return names;
  }
  ControllerConfig::Kind kind() const override { return ControllerConfig::Kind::kCascade; }
  std::unique_ptr<controllers::Controller> Make(const ControllerConfig& c,
                                                double period_s) const override {
    return std::make_unique<controllers::CascadeController>(c.inner, c.outer, period_s,
                                                            c.discretization, c.limits);
  }
  // v = inner(outer(r - y) - y): the inner block's gain is the loop's.
  void ScaleGains(ControllerConfig& c, double g) const override {
    for (double& coefficient : c.inner.num) coefficient *= g;
  }
  std::vector<TransferFunction> Blocks(const ControllerConfig& c) const override {
    return {c.inner, c.outer};
  }
  // v = C1 (C2 (r - y) - y): from -y it is C1 (1 + C2), from r it is C1 C2; each block is
  // discretized on its own, and the two series connections share A and C.
  LinearController Linear(const ControllerConfig& c, const StateSpace& plant,
                          double period_s) const override {
    const StateSpace inner = controllers::Realize(c.inner), outer = controllers::Realize(c.outer);
    LinearController l;
    l.open_loop = controllers::Series(controllers::Series(PlusOne(outer), inner), plant);
    const StateSpace inner_d = controllers::Discretize(inner, period_s, c.discretization);
    const StateSpace outer_d = controllers::Discretize(outer, period_s, c.discretization);
    l.from_minus_y = controllers::Series(PlusOne(outer_d), inner_d);
    const StateSpace from_r = controllers::Series(outer_d, inner_d);
    l.b_r = from_r.b;
    l.d_r = from_r.d;
    return l;
  }

 private:
  void ReadBlocks(YamlMap& map, ControllerConfig& c) const override {
    c.inner = ReadBlock(map, "inner");
    c.outer = ReadBlock(map, "outer");
  }
  void RecordBlocks(const ControllerConfig& c, YAML::Node& n) const override {
    n["inner"] = record::Block(c.inner);
    n["outer"] = record::Block(c.outer);
  }
};

}  // namespace

const ControllerDescriptor& TransferFunctionDescriptor() {
  static const TransferFunctionKind descriptor;
  return descriptor;
}

const ControllerDescriptor& CascadeDescriptor() {
  static const CascadeKind descriptor;
  return descriptor;
}

}  // namespace gearsim::sim
