#include "sim/scenario/controller_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <complex>
#include <stdexcept>

#include "controllers/pole_placement.h"
#include "sim/core/units.h"

namespace gearsim::sim {
namespace {

// One transfer function: `num`/`den` (highest power first), or `zeros`/`poles`/`gain` (real
// roots), or the time-constant form `gain`, `zeros_rad_s`, `integrators`, `poles_rad_s`.
// `validate` false for a factor of a series list: only the product must be proper.
controllers::TransferFunction ReadTransferFunction(YamlMap map, bool validate = true) {
  controllers::TransferFunction tf;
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
    tf = controllers::TransferFunction::FromZerosPolesGain(
        zeros, poles, map.Number("gain", 1.0, map.Range("gain")));
  } else if (corners) {
    const double gain = map.Number("gain", 1.0, map.Range("gain"));
    const int integrators = map.Integer("integrators", 0, map.Range("integrators"));
    const auto zeros = map.NumberList("zeros_rad_s", true);
    const auto poles = map.NumberList("poles_rad_s", true);
    ValidateAt(map, [&] {
      tf = controllers::TransferFunction::FromTimeConstants(gain, zeros, integrators, poles);
    });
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
controllers::TransferFunction ReadBlock(YamlMap& map, const std::string& key) {
  if (!map.IsList(key)) return ReadTransferFunction(map.Map(key));
  controllers::TransferFunction product{{1.0}, {1.0}};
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

// The gains: designed from `design: {settling_time_s, damping}` on the nominal model, or given.
void ReadGains(YamlMap& map, bool integral, ControllerConfig& c) {
  controllers::StateFeedbackParams& sf = c.state_feedback;
  const controllers::StateSpace& m = sf.model;
  const long n = m.a.rows();
  if (map.Has("design") == map.Has("gain")) {
    map.Fail(map.Has("gain") ? "gain" : "design",
             map.Has("gain") ? "give either design (from specs) or gain (explicit), not both"
                             : "missing; expected design: {settling_time_s, damping} or an "
                               "explicit gain list");
  }
  if (map.Has("design")) {
    YamlMap spec = map.Map("design");
    const double settling_s =
        spec.Number("settling_time_s", std::nullopt, spec.Range("settling_time_s"));
    const double damping =
        spec.Number("damping", controllers::kDefaultDominantDamping, spec.Range("damping"));
    spec.Finish();
    controllers::StateFeedbackDesign design;
    ValidateAt(map, [&] {
      try {
        design = integral ? controllers::DesignIntegral(m.a, m.b, m.c, settling_s, damping)
                          : controllers::DesignFeedforward(m.a, m.b, m.c, settling_s, damping);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("design: ") + e.what());
      }
    });
    sf.gain = design.gain;
    sf.reference_gain = design.reference_gain;
    if (integral) sf.integral_gain = design.integral_gain;
    c.state_feedback_origin.design = design;
    return;
  }
  const std::vector<double> gain = map.NumberList("gain", false);
  if (static_cast<long>(gain.size()) != n) {
    map.Fail("gain",
             fmt::format("expected {} entries, one per state (see scenes/README.md), got {}", n,
                         gain.size()));
  }
  const Bounds entries = map.Range("gain");
  for (double g : gain) {
    map.Require(entries.Contains(g), "gain",
                fmt::format("entries in [{:g}, {:g}]", entries.low, entries.high), g);
  }
  sf.gain = Eigen::Map<const Eigen::RowVectorXd>(gain.data(), n);
  if (integral) {
    sf.integral_gain = map.Number("integral_gain", std::nullopt, map.Range("integral_gain"));
  } else {
    sf.reference_gain =
        map.Number("reference_gain", controllers::ReferenceGain(m.a, m.b, m.c, sf.gain),
                   map.Range("reference_gain"));
  }
}

// The closed loop's eigenvalues (with the integrator state for the integral form).
std::vector<std::complex<double>> ClosedLoopPoles(const controllers::StateFeedbackParams& sf) {
  const controllers::StateSpace loop = controllers::LoopAtPlantInput(sf, sf.model);
  const Eigen::VectorXcd eig = (loop.a - loop.b * loop.c).eigenvalues();
  return {eig.data(), eig.data() + eig.size()};
}

void ReadEstimator(YamlMap map, ControllerConfig& c) {
  controllers::StateFeedbackParams& sf = c.state_feedback;
  const long n = sf.model.a.rows();
  const std::string type =
      map.Choice("type", {"observer", "filtered_derivative", "ideal_state"}, "observer");
  sf.estimator = type == "ideal_state"           ? controllers::Estimator::kIdealState
                 : type == "filtered_derivative" ? controllers::Estimator::kFilteredDerivative
                                                 : controllers::Estimator::kObserver;
  sf.derivative_filter_s =
      map.Number("derivative_filter_s", 2e-3, map.Range("derivative_filter_s"));
  const double speedup =
      map.Number("speedup", controllers::kDefaultObserverSpeedup, map.Range("speedup"));
  const std::vector<double> re = map.NumberList("poles_re", true);
  const std::vector<double> im = map.NumberList("poles_im", true);
  if (re.size() != im.size()) {
    map.Fail("poles_im", fmt::format("must have as many entries as poles_re ({}), got {}",
                                     re.size(), im.size()));
  }
  if (sf.estimator == controllers::Estimator::kObserver && !re.empty()) {
    for (std::size_t i = 0; i < re.size(); ++i) sf.observer_poles.emplace_back(re[i], im[i]);
  } else if (sf.estimator == controllers::Estimator::kObserver) {
    // A factor faster than the n slowest closed-loop poles; a conjugate pair stays together.
    auto poles = ClosedLoopPoles(sf);
    std::sort(poles.begin(), poles.end(), [](auto x, auto y) {
      return std::abs(x) != std::abs(y) ? std::abs(x) < std::abs(y) : x.imag() > y.imag();
    });
    poles.resize(n);
    if (poles.back().imag() > 0.0) {
      map.Fail("speedup",
               "the slowest closed-loop poles split a conjugate pair; give the "
               "observer's poles as poles_re and poles_im");
    }
    for (const auto& p : poles) sf.observer_poles.push_back(speedup * p);
    c.state_feedback_origin.observer_speedup = speedup;
  }
  ValidateAt(map, [&] { sf.Validate(); });
  map.Finish();
}

void ReadStateFeedback(YamlMap& map, bool integral, const controllers::StateSpace& design_model,
                       ControllerConfig& c) {
  c.state_feedback.model = design_model;
  c.state_feedback.limits = c.limits;
  ReadGains(map, integral, c);
  ReadEstimator(map.Map("estimator"), c);
}

}  // namespace

namespace {

// The PID's difference rules by their scenario names (the record writes them back).
const std::vector<std::string> kDifferenceRules = {"forward_euler", "backward_euler", "tustin"};

controllers::DifferenceRule DifferenceRuleOf(const std::string& name) {
  return name == "forward_euler"    ? controllers::DifferenceRule::kForwardEuler
         : name == "backward_euler" ? controllers::DifferenceRule::kBackwardEuler
                                    : controllers::DifferenceRule::kTustin;
}

}  // namespace

ControllerConfig ReadController(YamlMap map, double command_min, double command_max,
                                const controllers::StateSpace& design_model,
                                double control_period_s) {
  ControllerConfig c;
  const std::string kind = map.Choice(
      "type", {"pid", "transfer_function", "cascade", "state_feedback", "integral_state_feedback"},
      std::nullopt);
  if (kind == "pid") {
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
    pid.command_min = command_min;
    pid.command_max = command_max;
    ValidateAt(map, [&] { pid.Validate(control_period_s); });
    map.Finish();
    return c;
  }
  if (kind == "state_feedback" || kind == "integral_state_feedback") {
    c.kind = ControllerConfig::Kind::kStateFeedback;
    const std::string aw = map.Choice("anti_windup", {"clamp", "none"}, "clamp");
    c.limits = {command_min, command_max,
                aw == "none" ? controllers::AntiWindup::kNone : controllers::AntiWindup::kClamp};
    ReadStateFeedback(map, kind == "integral_state_feedback", design_model, c);
    map.Finish();
    return c;
  }
  if (kind == "transfer_function") {
    c.kind = ControllerConfig::Kind::kTransferFunction;
    c.transfer_function = ReadBlock(map, "tf");
  } else {
    c.kind = ControllerConfig::Kind::kCascade;
    c.inner = ReadBlock(map, "inner");
    c.outer = ReadBlock(map, "outer");
  }
  const std::string method = map.Choice("discretization", {"tustin", "zoh"}, "tustin");
  c.discretization.method =
      method == "zoh" ? controllers::Discretization::kZoh : controllers::Discretization::kTustin;
  // In Hz, or rad/s (the recorded scenario's key). tan(w T / 2) / w is infinite at Nyquist.
  if (map.Has("prewarp_Hz") && map.Has("prewarp_rad_s")) {
    map.Fail("prewarp_rad_s", "give either prewarp_Hz or prewarp_rad_s, not both");
  }
  const double nyquist_Hz = 0.5 / control_period_s;
  c.discretization.prewarp_rad_s =
      map.Has("prewarp_rad_s")
          ? map.Number("prewarp_rad_s", std::nullopt, FromBelow(0.0, 2.0 * kPi * nyquist_Hz))
          : 2.0 * kPi * map.Number("prewarp_Hz", 0.0, FromBelow(0.0, nyquist_Hz));
  map.Number("prewarp_rad_s", 0.0);  // known key
  const std::string aw = map.Choice("anti_windup", {"clamp", "none"}, "clamp");
  c.limits = {command_min, command_max,
              aw == "none" ? controllers::AntiWindup::kNone : controllers::AntiWindup::kClamp};
  map.Finish();
  return c;
}

}  // namespace gearsim::sim
