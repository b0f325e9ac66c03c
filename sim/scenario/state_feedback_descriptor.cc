// State feedback u = N r - K x_hat (or the integral form with x_I), the state estimated by an
// observer or a filtered derivative, or taken ideal (docs/model.md section 4); gains designed on
// the nominal model from settling time and damping, or given.

#include <fmt/format.h>

#include <algorithm>
#include <complex>

#include "controllers/pole_placement.h"
#include "controllers/state_feedback.h"
#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/record_values.h"

namespace gearsim::sim {
namespace {

using controllers::StateSpace;
using record::AntiWindupName;
using record::List;
using record::Number;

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

YAML::Node StateFeedbackSection(const controllers::StateFeedbackParams& sf) {
  YAML::Node c;
  c["type"] = sf.integral_gain ? "integral_state_feedback" : "state_feedback";
  c["gain"] = List({sf.gain.data(), sf.gain.data() + sf.gain.size()});
  if (sf.integral_gain) {
    c["integral_gain"] = Number(*sf.integral_gain);
  } else {
    c["reference_gain"] = Number(sf.reference_gain);
  }
  c["anti_windup"] = AntiWindupName(sf.limits.anti_windup);
  YAML::Node e;
  using controllers::Estimator;
  e["type"] = sf.estimator == Estimator::kIdealState           ? "ideal_state"
              : sf.estimator == Estimator::kFilteredDerivative ? "filtered_derivative"
                                                               : "observer";
  e["derivative_filter_s"] = Number(sf.derivative_filter_s);
  if (sf.estimator == Estimator::kObserver) {
    std::vector<double> re, im;
    for (const auto& p : sf.observer_poles) {
      re.push_back(p.real());
      im.push_back(p.imag());
    }
    e["poles_re"] = List(re);
    e["poles_im"] = List(im);
  }
  c["estimator"] = e;
  return c;
}

class StateFeedbackKind final : public ControllerDescriptor {
 public:
  std::span<const char* const> types() const override {
    static const char* const names[] = {"state_feedback", "integral_state_feedback"};
    return names;
  }
  ControllerConfig::Kind kind() const override { return ControllerConfig::Kind::kStateFeedback; }

  void Read(YamlMap& map, const std::string& type, const ControllerContext& context,
            ControllerConfig& c) const override {
    c.kind = kind();
    c.limits = ReadClampedRange(map, context);
    ReadStateFeedback(map, type == "integral_state_feedback", context.design_model, c);
  }
  YAML::Node Record(const ControllerConfig& c) const override {
    return StateFeedbackSection(c.state_feedback);
  }

  std::unique_ptr<controllers::Controller> Make(const ControllerConfig& c,
                                                double period_s) const override {
    return std::make_unique<controllers::StateFeedbackController>(c.state_feedback, period_s);
  }
  CommandRange Limits(const ControllerConfig& c) const override {
    return {c.state_feedback.limits.min, c.state_feedback.limits.max};
  }
  void ScaleGains(ControllerConfig& c, double g) const override {
    c.state_feedback.gain *= g;
    c.state_feedback.reference_gain *= g;
    if (c.state_feedback.integral_gain) *c.state_feedback.integral_gain *= g;
  }

  std::vector<controllers::TransferFunction> Blocks(const ControllerConfig&) const override {
    return {};
  }
  LinearController Linear(const ControllerConfig& c, const StateSpace& plant,
                          double period_s) const override {
    LinearController l;
    l.open_loop = controllers::LoopAtPlantInput(c.state_feedback, plant);
    l.closed_loop = controllers::SampledClosedLoop(c.state_feedback, plant, period_s);
    return l;
  }
  std::optional<StateSpace> AtRest(const ControllerConfig& c, double period_s) const override {
    if (c.state_feedback.estimator == controllers::Estimator::kIdealState) return std::nullopt;
    return controllers::MeasurementToCommand(c.state_feedback, period_s);
  }
  const controllers::StateFeedbackParams* StateFeedback(const ControllerConfig& c) const override {
    return &c.state_feedback;
  }
};

}  // namespace

const ControllerDescriptor& StateFeedbackDescriptor() {
  static const StateFeedbackKind descriptor;
  return descriptor;
}

}  // namespace gearsim::sim
