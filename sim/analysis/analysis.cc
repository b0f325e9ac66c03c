#include "sim/analysis/analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "controllers/linear_analysis.h"
#include "controllers/state_feedback.h"
#include "models/servo_linear_model.h"
#include "sim/analysis/backlash_prediction.h"
#include "sim/analysis/linear_specs.h"
#include "sim/analysis/loop_response.h"
#include "sim/analysis/numeric_linearization.h"
#include "sim/core/units.h"
#include "sim/scenario/loop_model.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

using controllers::Add;
using controllers::Multiply;
using controllers::Polynomial;
using controllers::TransferFunction;

nlohmann::json Complexes(const std::vector<std::complex<double>>& values) {
  std::vector<std::complex<double>> sorted = values;
  std::sort(sorted.begin(), sorted.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  nlohmann::json out = nlohmann::json::array();
  for (const auto& v : sorted) out.push_back({{"re", v.real()}, {"im", v.imag()}});
  return out;
}

nlohmann::json Matrix(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

// Every gain and phase crossover of L between w_min and w_max, with its margin.
void AddMargins(nlohmann::json& j, const std::function<std::complex<double>(double)>& loop,
                double w_min, double w_max) {
  const auto margins = controllers::LoopMargins(loop, w_min, w_max);
  nlohmann::json gain = nlohmann::json::array(), phase = nlohmann::json::array();
  for (const auto& c : margins.gain_crossovers) {
    gain.push_back(
        {{"frequency_rad_s", c.frequency_rad_s}, {"phase_margin_deg", RadToDeg(c.margin)}});
  }
  for (const auto& c : margins.phase_crossovers) {
    phase.push_back({{"frequency_rad_s", c.frequency_rad_s},
                     {"gain_margin", c.margin},
                     {"gain_margin_dB", 20.0 * std::log10(c.margin)}});
  }
  j["gain_crossovers"] = gain;
  j["phase_crossovers"] = phase;
}

nlohmann::json LoopDocument(const TransferFunction& loop, double w_min, double w_max) {
  nlohmann::json j;
  j["num"] = loop.num;
  j["den"] = loop.den;
  AddMargins(
      j,
      [&](double w) {
        return loop.At({0.0, w});
      },
      w_min, w_max);
  const Polynomial closed = Add(loop.den, loop.num);
  j["closed_loop_poles"] = Complexes(controllers::Roots(closed));
  j["closed_loop_stable"] = controllers::IsHurwitz(closed);
  int open_rhp = 0;
  double scale = 1.0;
  for (const auto& p : controllers::Roots(loop.den)) scale = std::max(scale, std::abs(p));
  for (const auto& p : controllers::Roots(loop.den)) open_rhp += p.real() > 1e-9 * scale;
  j["open_loop_rhp_poles"] = open_rhp;
  j["nyquist_encirclements"] = controllers::NyquistEncirclements(loop);
  nlohmann::json bands = nlohmann::json::array();
  for (const auto& b : controllers::StableGainBands(loop, 1e-4, 1e4)) {
    bands.push_back({{"low", b.low}, {"high", b.high}});
  }
  j["stable_gain_bands"] = bands;  // scalar factors k on L for which 1 + k L is stable
  return j;
}

nlohmann::json AnalyzeMaglev(const ScenarioConfig& config) {
  nlohmann::json j;
  const models::MaglevLinearModel m = models::LinearizeMaglev(config.maglev);
  const models::MaglevOperatingPoint op = models::OperatingPoint(config.maglev);
  const Eigen::Matrix3d& a = m.a;
  const Eigen::Vector3d& b = m.b;
  j["operating_point"] = {
      {"gap_m", op.gap_m}, {"current_A", op.current_A}, {"voltage_V", op.voltage_V}};
  j["plant"]["state"] = {"h - h_eq (m)", "h' (m/s)", "i - i_eq (A)"};
  j["plant"]["A"] = Matrix(a);
  j["plant"]["B"] = Matrix(b);
  // y = h: P(s) = A[1][2] B[2] / ((s - A[2][2]) (s^2 - A[1][1] s - A[1][0])).
  const TransferFunction plant{{m.a(1, 2) * m.b[2]},
                               Multiply({1.0, -m.a(2, 2)}, {1.0, -m.a(1, 1), -m.a(1, 0)})};
  j["plant"]["tf"] = {{"num", plant.num}, {"den", plant.den}};
  j["open_loop_poles"] = Complexes(controllers::Roots(plant.den));
  j["reachability_rank"] = controllers::NumericalRank(controllers::ReachabilityMatrix(a, b));
  j["observability_rank"] = {{"h", controllers::NumericalRank(controllers::ObservabilityMatrix(
                                       a, Eigen::RowVector3d(1, 0, 0)))},
                             {"i", controllers::NumericalRank(controllers::ObservabilityMatrix(
                                       a, Eigen::RowVector3d(0, 0, 1)))}};
  j["observability_note"] =
      "with i alone the rank is 1: the coil current obeys L di/dt + R i = v whatever the ball does "
      "(the linear model has no back-EMF from the ball), so no current record reveals h";

  // Pure velocity feedback v = K h': the loop K s P(s). For any K the closed loop keeps the
  // negative constant term of the plant's denominator, so no K stabilizes it; the Nyquist count
  // shows the same (N != P).
  nlohmann::json velocity = nlohmann::json::array();
  bool any_stable = false;
  for (double k : {-100.0, -10.0, -1.0, -0.1, 0.1, 1.0, 10.0, 100.0}) {
    const TransferFunction loop{Multiply({k, 0.0}, plant.num), plant.den};
    const bool stable = controllers::IsHurwitz(Add(loop.den, loop.num));
    any_stable = any_stable || stable;
    velocity.push_back({{"K", k},
                        {"nyquist_encirclements", controllers::NyquistEncirclements(loop)},
                        {"closed_loop_stable", stable}});
  }
  j["velocity_feedback"] = {{"open_loop_rhp_poles", 1},
                            {"trials", velocity},
                            {"can_stabilize", any_stable},
                            {"why",
                             "closed-loop stability needs N = P = 1 counter-clockwise "
                             "encirclement of -1; K s P(s) has L(0) = 0 and the constant "
                             "term of den + K s num stays negative"}};

  const ControllerConfig& c = config.controller;
  const double w_min = DescriptorOf(config).lowest_frequency_rad_s();
  const double w_max = kPi / config.time.control_period_s;
  if (c.kind == ControllerConfig::Kind::kTransferFunction) {
    j["loop"] = LoopDocument({Multiply(c.transfer_function.num, plant.num),
                              Multiply(c.transfer_function.den, plant.den)},
                             w_min, w_max);
  } else if (c.kind == ControllerConfig::Kind::kCascade) {
    const Polynomial n1 = Multiply(c.inner.num, plant.num), d1 = Multiply(c.inner.den, plant.den);
    j["inner_loop"] = LoopDocument({n1, d1}, w_min, w_max);
    // Outer loop: C2 T1 with T1 = n1 / (d1 + n1).
    const Polynomial d1_closed = Add(d1, n1);
    const TransferFunction outer{Multiply(c.outer.num, n1), Multiply(c.outer.den, d1_closed)};
    j["outer_loop"] = LoopDocument(outer, w_min, w_max);
    // The whole loop seen by y: v = C1 C2 r - C1 (1 + C2) y_m, so L = C1 (1 + C2) P.
    const Polynomial one_plus_c2 = Add(c.outer.den, c.outer.num);
    const TransferFunction total{Multiply(Multiply(c.inner.num, one_plus_c2), plant.num),
                                 Multiply(Multiply(c.inner.den, c.outer.den), plant.den)};
    const Polynomial closed = Add(total.den, total.num);
    j["cascade"] = {{"closed_loop_poles", Complexes(controllers::Roots(closed))},
                    {"closed_loop_stable", controllers::IsHurwitz(closed)}};
  }
  return j;
}

nlohmann::json AnalyzeServo(const ScenarioConfig& config) {
  nlohmann::json j;
  const models::ServoLinearModel m = models::LinearizeServo(config.servo);
  Eigen::Matrix2d a;
  a << 0.0, 1.0, 0.0, m.a_per_s;
  const Eigen::Vector2d b(0.0, m.b_rad_per_V_s2);
  const Eigen::RowVector2d c(m.sensor_gain_V_per_rad, 0.0);
  j["plant"]["state"] = {"theta_l (rad)", "w_l (rad/s)"};
  j["plant"]["A"] = Matrix(a);
  j["plant"]["B"] = Matrix(b);
  j["plant"]["C"] = Matrix(c);
  const TransferFunction plant{{m.numerator},
                               {m.denominator[0], m.denominator[1], m.denominator[2]}};
  j["plant"]["tf_rad_per_V"] = {{"num", plant.num}, {"den", plant.den}};
  j["plant"]["J_eq_kg_m2"] = m.j_eq_kg_m2;
  j["open_loop_poles"] = Complexes(controllers::Roots(plant.den));
  j["reachability_rank"] = controllers::NumericalRank(controllers::ReachabilityMatrix(a, b));
  j["observability_rank"] = {
      {"potentiometer", controllers::NumericalRank(controllers::ObservabilityMatrix(a, c))}};
  const ControllerConfig& ctl = config.controller;
  TransferFunction controller;
  if (ctl.kind == ControllerConfig::Kind::kPid)
    controller = controllers::PidTransferFunction(ctl.pid);
  if (ctl.kind == ControllerConfig::Kind::kTransferFunction) controller = ctl.transfer_function;
  if (!controller.den.empty()) {
    j["controller_tf"] = {{"num", controller.num}, {"den", controller.den}};
    j["loop"] = LoopDocument(
        {Multiply(controller.num, plant.num), Multiply(controller.den, plant.den)},
        DescriptorOf(config).lowest_frequency_rad_s(), kPi / config.time.control_period_s);
  }
  return j;
}

std::string Poles(const nlohmann::json& poles) {
  std::string out;
  for (const auto& p : poles) {
    const double im = p["im"];
    out += im == 0.0 ? fmt::format("{:.5g}  ", double(p["re"]))
                     : fmt::format("{:.5g}{:+.5g}j  ", double(p["re"]), im);
  }
  return out;
}

std::string MatrixText(const nlohmann::json& rows) {
  std::string out = "[";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out += i ? "; " : "";
    for (std::size_t k = 0; k < rows[i].size(); ++k)
      out += fmt::format("{}{:.6g}", k ? ", " : "", double(rows[i][k]));
  }
  return out + "]";
}

std::string LoopText(const std::string& name, const nlohmann::json& loop) {
  std::string out = fmt::format("{}:\n", name);
  for (const auto& c : loop["gain_crossovers"]) {
    out += fmt::format("  gain crossover  {:.5g} rad/s, phase margin {:.4g} deg\n",
                       double(c["frequency_rad_s"]), double(c["phase_margin_deg"]));
  }
  for (const auto& c : loop["phase_crossovers"]) {
    out += fmt::format("  phase crossover {:.5g} rad/s, gain margin {:.4g} ({:.3g} dB)\n",
                       double(c["frequency_rad_s"]), double(c["gain_margin"]),
                       double(c["gain_margin_dB"]));
  }
  out += fmt::format("  closed-loop poles {}\n  closed loop {}\n", Poles(loop["closed_loop_poles"]),
                     loop["closed_loop_stable"] ? "stable" : "UNSTABLE");
  out += fmt::format(
      "  Nyquist: {} counter-clockwise encirclement(s) of -1, {} open-loop RHP pole(s)\n",
      int(loop["nyquist_encirclements"]), int(loop["open_loop_rhp_poles"]));
  for (const auto& band : loop["stable_gain_bands"]) {
    out += fmt::format("  stable for loop gain factors k in [{:.5g}, {:.5g}]\n",
                       double(band["low"]), double(band["high"]));
  }
  return out;
}

// The loop as it runs: margins of L(e^(j w T)) up to the Nyquist frequency and the closed loop's
// z-poles (with their s-plane equivalents ln(z) / T).
nlohmann::json SampledDocument(const ScenarioLoop& loop, double w_min) {
  nlohmann::json j;
  const double t = loop.period_s;
  j["period_s"] = t;
  if (loop.sampled_open_loop) {
    AddMargins(
        j, [&](double w) { return SampledAt(*loop.sampled_open_loop, w, t); }, w_min,
        kPi / t * (1.0 - 1e-9));
  }
  const Eigen::VectorXcd z = loop.sampled_closed_loop.f.eigenvalues();
  std::vector<std::complex<double>> zs(z.data(), z.data() + z.size()), ss;
  double largest = 0.0;
  for (const auto& p : zs) {
    largest = std::max(largest, std::abs(p));
    if (std::abs(p) > 1e-12) ss.push_back(std::log(p) / t);
  }
  j["closed_loop_z_poles"] = Complexes(zs);
  j["closed_loop_s_equivalents"] = Complexes(ss);  // ln(z) / T; z = 0 poles left out
  j["largest_z_pole_magnitude"] = largest;
  j["closed_loop_stable"] = largest < 1.0;
  return j;
}

// State feedback: the gains, where they put the poles, the observer, the steady state.
nlohmann::json StateFeedbackDocument(const ScenarioConfig& config, const ScenarioLoop& loop) {
  const controllers::StateFeedbackParams& sf = config.controller.state_feedback;
  nlohmann::json j;
  j["K"] = Matrix(sf.gain);
  if (sf.integral_gain) {
    j["K_I"] = *sf.integral_gain;
  } else {
    j["Nbar"] = sf.reference_gain;
  }
  const auto& origin = config.controller.state_feedback_origin;
  if (origin.design) {
    j["designed_poles"] = Complexes(origin.design->poles);
    j["K_sylvester"] = Matrix(origin.design->gain_sylvester);
    j["eigenvector_condition"] = origin.design->eigenvector_condition;
  }
  const char* estimators[] = {"observer", "filtered_derivative", "ideal_state"};
  j["estimator"] = estimators[static_cast<int>(sf.estimator)];
  if (sf.estimator == controllers::Estimator::kObserver) {
    j["observer_poles"] = Complexes(sf.observer_poles);
  }
  // The loop with the ideal state, continuous, on the simulated plant.
  const Eigen::VectorXcd eig =
      (loop.open_loop.a - loop.open_loop.b * loop.open_loop.c).eigenvalues();
  j["continuous_closed_loop_poles"] = Complexes({eig.data(), eig.data() + eig.size()});
  const controllers::SteadyStateGains g =
      controllers::LoopSteadyState(sf, loop.plant, loop.period_s);
  j["steady_state"] = {{"alpha", g.alpha},
                       {"beta_per_V", g.beta},
                       {"meaning",
                        "y_ss = alpha r + beta d for constant r and input voltage d, "
                        "sampled loop with the estimator, on the simulated plant"}};
  return j;
}

// The model measured on the simulation next to the analytic one, and how far apart they are.
nlohmann::json NumericDocument(const ScenarioConfig& config) {
  const NumericLinearization numeric = LinearizeNumerically(config);
  const controllers::StateSpace analytic = DescriptorOf(config).LoopModel(config);
  auto relative = [](const Eigen::MatrixXd& measured, const Eigen::MatrixXd& model) {
    return (measured - model).cwiseAbs().maxCoeff() / model.cwiseAbs().maxCoeff();
  };
  return {{"method", "central differences of the simulated plant over one control period"},
          {"operating_point", numeric.operating_point},
          {"period_s", numeric.period_s},
          {"Ad", Matrix(numeric.ad)},
          {"Bd", Matrix(numeric.bd)},
          {"A", Matrix(numeric.a)},
          {"B", Matrix(numeric.b)},
          {"A_minus_analytic", Matrix(numeric.a - analytic.a)},
          {"B_minus_analytic", Matrix(numeric.b - analytic.b)},
          {"A_max_relative_difference", relative(numeric.a, analytic.a)},
          {"B_max_relative_difference", relative(numeric.b, analytic.b)}};
}

// The scene's specs as the linear model judges them, in the fields of metrics.json's "specs".
nlohmann::json SpecsDocument(const ScenarioConfig& config, const LinearSpecVerdict& verdict) {
  const LoopUnits units = UnitsOf(config.plant);
  nlohmann::json checks = nlohmann::json::array();
  for (const SpecCheck& c : verdict.checks) {
    checks.push_back(
        {{"metric", c.name}, {"value", c.value}, {"limit", c.limit}, {"passed", c.passed}});
  }
  return {{"source",
           "the scene's metrics.specs, judged as a run judges them, on the loop as it runs "
           "(sampled, linear, no saturation)"},
          {"steady_state_error_" + std::string(units.edge),
           units.edge_per_si * verdict.values.steady_state_error},
          {"checks", checks},
          {"not_judged", verdict.not_judged},
          {"passed", verdict.passed}};
}

}  // namespace

nlohmann::json AnalyzeScenario(const ScenarioConfig& config) {
  nlohmann::json j =
      config.plant == PlantKind::kServo ? AnalyzeServo(config) : AnalyzeMaglev(config);
  j["numeric_linearization"] = NumericDocument(config);
  const ScenarioLoop loop = LoopOf(config);
  j["sampled_loop"] = SampledDocument(loop, DescriptorOf(config).lowest_frequency_rad_s());
  // The step the scene makes, as the sampled linear loop answers it (no saturation, no d).
  const double step = config.reference.step_size();
  const double band = SettlingBand(config.metrics, step) / std::abs(step);
  const PredictedStep predicted =
      PredictStep(loop, band, config.time.duration_s - config.reference.step_time_s());
  auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  j["sampled_loop"]["predicted_step"] = {
      {"band_fraction", band},
      {"final_value_per_unit_step", predicted.final_value},
      {"overshoot_pct", predicted.step.overshoot_pct},
      {"settling_time_s", optional(predicted.step.settling_time_s)},
      {"rise_time_s", optional(predicted.step.rise_time_s)}};
  j["specs"] = SpecsDocument(config, JudgeSpecsOnLinearModel(config, loop));
  if (config.controller.kind == ControllerConfig::Kind::kStateFeedback) {
    j["state_feedback"] = StateFeedbackDocument(config, loop);
    const TransferFunction open = controllers::ToTransferFunction(loop.open_loop);
    j["loop"] = LoopDocument(open, DescriptorOf(config).lowest_frequency_rad_s(),
                             kPi / config.time.control_period_s);
    j["loop"]["broken_at"] =
        "the plant input, ideal state: L = K (sI - A)^-1 B (augmented with x_I)";
  }
  if (config.plant == PlantKind::kServo && config.servo.train.motor_load.backlash_rad > 0.0) {
    j["backlash_limit_cycle"] = ToJson(PredictBacklashCycle(config));
  }
  j["scenario_file"] = config.source_file;
  j["plant_type"] = DescriptorOf(config).type();
  return j;
}

std::string AnalysisReport(const nlohmann::json& j) {
  std::string out = fmt::format("analysis of {} ({})\n", std::string(j["scenario_file"]),
                                std::string(j["plant_type"]));
  if (j.contains("operating_point")) {
    out += fmt::format("operating point  h_eq = {:.6g} m, i_eq = {:.6g} A, V = {:.4g} V\n",
                       double(j["operating_point"]["gap_m"]),
                       double(j["operating_point"]["current_A"]),
                       double(j["operating_point"]["voltage_V"]));
  }
  out += fmt::format("analytic model   A = {}  B = {}\n", MatrixText(j["plant"]["A"]),
                     MatrixText(j["plant"]["B"]));
  const nlohmann::json& numeric = j["numeric_linearization"];
  out += fmt::format(
      "numeric model    A = {}  B = {}\n  (the simulation, {}; largest difference from the "
      "analytic model: A {:.3g}, B {:.3g} relative)\n",
      MatrixText(numeric["A"]), MatrixText(numeric["B"]), std::string(numeric["operating_point"]),
      double(numeric["A_max_relative_difference"]), double(numeric["B_max_relative_difference"]));
  out += fmt::format("open-loop poles  {}\n", Poles(j["open_loop_poles"]));
  out += fmt::format("reachability rank {}\n", int(j["reachability_rank"]));
  for (const auto& [sensor, rank] : j["observability_rank"].items()) {
    out += fmt::format("observability rank with {}: {}\n", sensor, int(rank));
  }
  if (j.contains("observability_note"))
    out += fmt::format("  ({})\n", std::string(j["observability_note"]));
  if (j.contains("velocity_feedback")) {
    out += fmt::format("velocity feedback v = K h' can stabilize it: {}\n  ({})\n",
                       j["velocity_feedback"]["can_stabilize"] ? "yes" : "no",
                       std::string(j["velocity_feedback"]["why"]));
  }
  for (const char* loop : {"loop", "inner_loop", "outer_loop"}) {
    if (j.contains(loop)) out += LoopText(loop, j[loop]);
  }
  const nlohmann::json& sampled = j["sampled_loop"];
  out += fmt::format("sampled loop (as it runs, Ts = {:g} s):\n", double(sampled["period_s"]));
  if (sampled.contains("gain_crossovers")) {
    for (const auto& c : sampled["gain_crossovers"]) {
      out += fmt::format("  gain crossover  {:.5g} rad/s, phase margin {:.4g} deg\n",
                         double(c["frequency_rad_s"]), double(c["phase_margin_deg"]));
    }
    for (const auto& c : sampled["phase_crossovers"]) {
      out += fmt::format("  phase crossover {:.5g} rad/s, gain margin {:.4g} ({:.3g} dB)\n",
                         double(c["frequency_rad_s"]), double(c["gain_margin"]),
                         double(c["gain_margin_dB"]));
    }
  }
  out +=
      fmt::format("  closed-loop z-poles: largest |z| = {:.6g}, {}\n  s-equivalents ln(z)/Ts: {}\n",
                  double(sampled["largest_z_pole_magnitude"]),
                  sampled["closed_loop_stable"] ? "stable" : "UNSTABLE",
                  Poles(sampled["closed_loop_s_equivalents"]));
  const nlohmann::json& step = sampled["predicted_step"];
  auto seconds = [](const nlohmann::json& v) {
    return v.is_null() ? std::string("never") : fmt::format("{:.4f} s", double(v));
  };
  out += fmt::format(
      "  predicted step (no saturation, no d): overshoot {:.3f} %, settling {} (band +-{:g} %), "
      "rise {}\n",
      double(step["overshoot_pct"]), seconds(step["settling_time_s"]),
      100.0 * double(step["band_fraction"]), seconds(step["rise_time_s"]));
  if (j.contains("state_feedback")) {
    const nlohmann::json& sf = j["state_feedback"];
    out += fmt::format("state feedback: K = {}{}, estimator {}\n", MatrixText(sf["K"]),
                       sf.contains("K_I") ? fmt::format(", K_I = {:.6g}", double(sf["K_I"]))
                                          : fmt::format(", Nbar = {:.6g}", double(sf["Nbar"])),
                       std::string(sf["estimator"]));
    if (sf.contains("observer_poles"))
      out += fmt::format("  observer poles {}\n", Poles(sf["observer_poles"]));
    out += fmt::format("  continuous closed-loop poles (ideal state) {}\n",
                       Poles(sf["continuous_closed_loop_poles"]));
    out +=
        fmt::format("  steady state y_ss = {:.10g} r + {:.6g} d (d in V)\n",
                    double(sf["steady_state"]["alpha"]), double(sf["steady_state"]["beta_per_V"]));
  }
  if (j.contains("backlash_limit_cycle")) {
    const nlohmann::json& b = j["backlash_limit_cycle"];
    out += fmt::format("backlash limit cycle (describing function): {}\n",
                       std::string(b["formulation"]));
    if (b["available"] && b["cycles"].empty()) out += "  no intersection: no cycle predicted\n";
    for (const auto& c : b["cycles"]) {
      out += fmt::format("  {:.4g} Hz, load-angle first harmonic {:.4g} deg, gap {:.4g} deg ({})\n",
                         double(c["frequency_Hz"]), double(c["output_amplitude_deg"]),
                         double(c["gap_amplitude_deg"]), c["stable"] ? "attracting" : "repelling");
    }
  }
  if (j.contains("cascade")) {
    out += fmt::format("cascade closed loop: {}, poles {}\n",
                       j["cascade"]["closed_loop_stable"] ? "stable" : "UNSTABLE",
                       Poles(j["cascade"]["closed_loop_poles"]));
  }
  const nlohmann::json& specs = j["specs"];
  if (!specs["checks"].empty() || !specs["not_judged"].empty()) {
    out +=
        "the scene's specs on the linear model (sampled, no saturation), as a run judges them:\n";
  }
  for (const auto& c : specs["checks"]) {
    out += fmt::format("  spec {:<24} {:>10.4g} <= {:<8g} {}\n", std::string(c["metric"]),
                       double(c["value"]), double(c["limit"]), c["passed"] ? "met" : "NOT met");
  }
  for (const auto& why : specs["not_judged"]) {
    out += fmt::format("  not judged: {}\n", std::string(why));
  }
  return out;
}

}  // namespace gearsim::sim
