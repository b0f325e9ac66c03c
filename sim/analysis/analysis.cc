#include "sim/analysis/analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "controllers/linear_analysis.h"
#include "controllers/state_feedback.h"
#include "sim/core/units.h"
#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

using controllers::Add;
using controllers::Multiply;
using controllers::Polynomial;
using controllers::TransferFunction;

Poles Sorted(Poles values) {
  std::sort(values.begin(), values.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return values;
}

Poles Eigenvalues(const Eigen::MatrixXd& m) {
  const Eigen::VectorXcd e = m.eigenvalues();
  return Sorted({e.data(), e.data() + e.size()});
}

// Poles of P in the open right half plane, relative to the largest pole's size.
int OpenLoopRhpPoles(const TransferFunction& plant) {
  const Poles open = controllers::Roots(plant.den);
  double scale = 1.0;
  for (const auto& p : open) scale = std::max(scale, std::abs(p));
  int count = 0;
  for (const auto& p : open) count += p.real() > 1e-9 * scale;
  return count;
}

LoopAnalysis AnalyzeLoop(const TransferFunction& loop, double w_min, double w_max) {
  LoopAnalysis a;
  a.loop = loop;
  a.margins = controllers::LoopMargins([&](double w) { return loop.At({0.0, w}); }, w_min, w_max);
  const Polynomial closed = Add(loop.den, loop.num);
  a.closed_loop_poles = Sorted(controllers::Roots(closed));
  a.closed_loop_stable = controllers::IsHurwitz(closed);
  a.open_loop_rhp_poles = OpenLoopRhpPoles(loop);
  a.nyquist_encirclements = controllers::NyquistEncirclements(loop);
  a.stable_gain_bands = controllers::StableGainBands(loop, 1e-4, 1e4);
  return a;
}

int ObservabilityRankWith(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c) {
  return controllers::NumericalRank(controllers::ObservabilityMatrix(a, c));
}

// An unstable plant under pure velocity feedback v = K h': the loop K s P(s), tried for K of
// both signs over four decades. The closed loop keeps the constant term of the plant's
// denominator, so a real right-half-plane pole (that term of the other sign) stays whatever K
// (the maglev's); the Nyquist count shows the same (N != P).
VelocityFeedback AnalyzeVelocityFeedback(const TransferFunction& plant) {
  VelocityFeedback v;
  v.open_loop_rhp_poles = OpenLoopRhpPoles(plant);
  for (double k : {-100.0, -10.0, -1.0, -0.1, 0.1, 1.0, 10.0, 100.0}) {
    const TransferFunction loop{Multiply({k, 0.0}, plant.num), plant.den};
    const bool stable = controllers::IsHurwitz(Add(loop.den, loop.num));
    v.can_stabilize = v.can_stabilize || stable;
    v.trials.push_back({k, controllers::NyquistEncirclements(loop), stable});
  }
  const int p = v.open_loop_rhp_poles;
  const std::string needs =
      fmt::format("closed-loop stability needs N = P = {} counter-clockwise encirclement{} of -1",
                  p, p == 1 ? "" : "s");
  // den's constant term of the other sign than its leading one: a real pole in the right half
  // plane that no K s num can move, since it adds nothing to the constant term.
  if (plant.den.front() * plant.den.back() < 0.0) {
    v.why = needs + "; K s P(s) has L(0) = 0 and the constant term of den + K s num stays negative";
  } else {
    v.why = needs + (v.can_stabilize ? "; a K among the trials gives it"
                                     : "; no K among the trials gives it");
  }
  return v;
}

// The plant's model and structure (the descriptor's description), and the classic loops of a
// controller made of transfer-function blocks.
void AnalyzePlant(const ScenarioConfig& config, Analysis& a) {
  a.plant = DescriptorOf(config).Describe(config);
  const TransferFunction& plant = a.plant.model;
  a.open_loop_poles = Sorted(controllers::Roots(plant.den));
  a.reachability_rank =
      controllers::NumericalRank(controllers::ReachabilityMatrix(a.plant.a, a.plant.b));
  for (const auto& [sensor, row] : a.plant.sensors)
    a.observability_ranks.push_back({sensor, ObservabilityRankWith(a.plant.a, row)});
  a.observability_note = a.plant.observability_note;
  if (OpenLoopRhpPoles(plant) > 0) a.velocity_feedback = AnalyzeVelocityFeedback(plant);

  const double w_min = DescriptorOf(config).lowest_frequency_rad_s();
  const double w_max = kPi / config.time.control_period_s;
  const std::vector<TransferFunction> blocks =
      DescriptorOf(config.controller).Blocks(config.controller);
  if (blocks.size() == 1) {  // a single block on e = r - y (a PID, a transfer function)
    a.controller = blocks[0];
    a.loop = AnalyzeLoop({Multiply(blocks[0].num, plant.num), Multiply(blocks[0].den, plant.den)},
                         w_min, w_max);
  } else if (blocks.size() == 2) {  // a cascade, inner block then outer
    const TransferFunction &inner = blocks[0], &outer_block = blocks[1];
    const Polynomial n1 = Multiply(inner.num, plant.num), d1 = Multiply(inner.den, plant.den);
    a.inner_loop = AnalyzeLoop({n1, d1}, w_min, w_max);
    // Outer loop: C2 T1 with T1 = n1 / (d1 + n1).
    const TransferFunction outer{Multiply(outer_block.num, n1),
                                 Multiply(outer_block.den, Add(d1, n1))};
    a.outer_loop = AnalyzeLoop(outer, w_min, w_max);
    // The whole loop seen by y: v = C1 C2 r - C1 (1 + C2) y_m, so L = C1 (1 + C2) P.
    const Polynomial one_plus_c2 = Add(outer_block.den, outer_block.num);
    const TransferFunction total{Multiply(Multiply(inner.num, one_plus_c2), plant.num),
                                 Multiply(Multiply(inner.den, outer_block.den), plant.den)};
    const Polynomial closed = Add(total.den, total.num);
    a.cascade = CascadeAnalysis{Sorted(controllers::Roots(closed)), controllers::IsHurwitz(closed)};
  }
}

// The loop as it runs: margins of L(e^(j w T)) up to the Nyquist frequency and the closed loop's
// z-poles (with their s-plane equivalents ln(z) / T), and the scene's step as it answers it.
SampledLoopAnalysis AnalyzeSampled(const ScenarioConfig& config, const ScenarioLoop& loop) {
  SampledLoopAnalysis s;
  const double t = loop.period_s;
  s.period_s = t;
  if (loop.sampled_open_loop) {
    s.margins = controllers::LoopMargins(
        [&](double w) { return SampledAt(*loop.sampled_open_loop, w, t); },
        DescriptorOf(config).lowest_frequency_rad_s(), kPi / t * (1.0 - 1e-9));
  }
  const Eigen::VectorXcd z = loop.sampled_closed_loop.f.eigenvalues();
  Poles ss;
  for (const auto& p : Poles(z.data(), z.data() + z.size())) {
    s.largest_z_pole_magnitude = std::max(s.largest_z_pole_magnitude, std::abs(p));
    if (std::abs(p) > 1e-12) ss.push_back(std::log(p) / t);
  }
  s.z_poles = Sorted({z.data(), z.data() + z.size()});
  s.s_equivalents = Sorted(ss);
  s.stable = s.largest_z_pole_magnitude < 1.0;
  // The step the scene makes, as the sampled linear loop answers it (no saturation, no d).
  const double step = config.reference.step_size();
  s.band_fraction = SettlingBand(config.metrics, step) / std::abs(step);
  s.predicted_step = PredictScenesStep(config, loop);
  return s;
}

// State feedback: the gains, where they put the poles, the observer, the steady state.
StateFeedbackAnalysis AnalyzeStateFeedback(const ScenarioConfig& config, const ScenarioLoop& loop) {
  const controllers::StateFeedbackParams& sf = config.controller.state_feedback;
  StateFeedbackAnalysis a;
  a.gain = sf.gain;
  a.integral_gain = sf.integral_gain;
  a.reference_gain = sf.reference_gain;
  a.design = config.controller.state_feedback_origin.design;
  if (a.design) a.design->poles = Sorted(a.design->poles);
  const char* estimators[] = {"observer", "filtered_derivative", "ideal_state"};
  a.estimator = estimators[static_cast<int>(sf.estimator)];
  if (sf.estimator == controllers::Estimator::kObserver)
    a.observer_poles = Sorted(sf.observer_poles);
  // The loop with the ideal state, continuous, on the simulated plant.
  a.continuous_closed_loop_poles =
      Eigenvalues(loop.open_loop.a - loop.open_loop.b * loop.open_loop.c);
  a.steady_state = controllers::LoopSteadyState(sf, loop.plant, loop.period_s);
  return a;
}

NumericModelAnalysis AnalyzeNumerically(const ScenarioConfig& config) {
  NumericModelAnalysis n;
  n.measured = LinearizeNumerically(config);
  const controllers::StateSpace analytic = DescriptorOf(config).LoopModel(config);
  auto relative = [](const Eigen::MatrixXd& measured, const Eigen::MatrixXd& model) {
    return (measured - model).cwiseAbs().maxCoeff() / model.cwiseAbs().maxCoeff();
  };
  n.a_minus_analytic = n.measured.a - analytic.a;
  n.b_minus_analytic = n.measured.b - analytic.b;
  n.a_max_relative_difference = relative(n.measured.a, analytic.a);
  n.b_max_relative_difference = relative(n.measured.b, analytic.b);
  return n;
}

// The hunting spec judged on the exact map (docs/model.md section 5), beside the linear ones.
void JudgeHuntingOnTheMap(const ScenarioConfig& config, Analysis& a) {
  if (!config.metrics.specs.hunting_pp_deg) return;
  if (!a.hunting || !a.hunting->available) {
    a.specs.not_judged.push_back(
        "hunting_pp_deg: " +
        (a.hunting ? a.hunting->note : std::string("no play in the motor-load mesh")));
    return;
  }
  a.specs.values.hunting_pp_deg = a.hunting->hunting_pp_deg();
  a.specs.checks = JudgeSpecs(a.specs.values, config.metrics.specs, UnitsOf(config.plant));
  a.specs.passed = AllPassed(a.specs.checks);
}

}  // namespace

Analysis AnalyzeScenario(const ScenarioConfig& config) {
  Analysis a;
  a.scenario_file = config.source_file;
  a.plant_type = DescriptorOf(config).type();
  a.units = DescriptorOf(config).units();
  AnalyzePlant(config, a);
  a.numeric = AnalyzeNumerically(config);
  const ScenarioLoop loop = LoopOf(config);
  a.sampled = AnalyzeSampled(config, loop);
  a.specs = JudgeSpecsOnLinearModel(config, loop, a.sampled.predicted_step);
  if (DescriptorOf(config.controller).StateFeedback(config.controller)) {
    a.state_feedback = AnalyzeStateFeedback(config, loop);
    a.loop = AnalyzeLoop(controllers::ToTransferFunction(loop.open_loop),
                         DescriptorOf(config).lowest_frequency_rad_s(),
                         kPi / config.time.control_period_s);
    a.loop->broken_at = "the plant input, ideal state: L = K (sI - A)^-1 B (augmented with x_I)";
  }
  if (const models::GearTrainParams* train = DescriptorOf(config).GearTrain(config)) {
    if (train->motor_load.backlash_rad > 0.0) {
      a.backlash = PredictBacklashCycle(config);
      // The hunting spec is judged from the scene's step too (a cycle a kick from rest may not
      // reach, docs/model.md section 5); without it the scan stays the kicks.
      HuntingSearch search;
      if (config.metrics.specs.hunting_pp_deg) search.steps_rad = {config.reference.step_size()};
      a.hunting = PredictHuntingCycles(config, search);
    }
    a.tooth_meshes = AnalyzeToothMeshes(config.servo(), config.time.physics_step_s);
  }
  JudgeHuntingOnTheMap(config, a);
  return a;
}

}  // namespace gearsim::sim
