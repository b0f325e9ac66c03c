// `gearsim analyze --json`: the typed analysis written out, units in the key names.

#include <cmath>

#include "sim/analysis/analysis.h"
#include "sim/core/units.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {
namespace {

using nlohmann::json;

json ComplexList(const Poles& values) {
  json out = json::array();
  for (const auto& v : values) out.push_back({{"re", v.real()}, {"im", v.imag()}});
  return out;
}

json Matrix(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (int i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

json Optional(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

void AddMargins(json& j, const controllers::Margins& margins) {
  json gain = json::array(), phase = json::array();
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

json Loop(const LoopAnalysis& l) {
  json j;
  j["num"] = l.loop.num;
  j["den"] = l.loop.den;
  AddMargins(j, l.margins);
  j["closed_loop_poles"] = ComplexList(l.closed_loop_poles);
  j["closed_loop_stable"] = l.closed_loop_stable;
  j["open_loop_rhp_poles"] = l.open_loop_rhp_poles;
  j["nyquist_encirclements"] = l.nyquist_encirclements;
  json bands = json::array();
  for (const auto& b : l.stable_gain_bands) bands.push_back({{"low", b.low}, {"high", b.high}});
  j["stable_gain_bands"] = bands;  // scalar factors k on L for which 1 + k L is stable
  if (!l.broken_at.empty()) j["broken_at"] = l.broken_at;
  return j;
}

json Sampled(const SampledLoopAnalysis& s) {
  json j;
  j["period_s"] = s.period_s;
  if (s.margins) AddMargins(j, *s.margins);
  j["closed_loop_z_poles"] = ComplexList(s.z_poles);
  j["closed_loop_s_equivalents"] = ComplexList(s.s_equivalents);  // ln(z) / T; z = 0 left out
  j["largest_z_pole_magnitude"] = s.largest_z_pole_magnitude;
  j["closed_loop_stable"] = s.stable;
  j["predicted_step"] = {{"band_fraction", s.band_fraction},
                         {"final_value_per_unit_step", s.predicted_step.final_value},
                         {"overshoot_pct", s.predicted_step.step.overshoot_pct},
                         {"settling_time_s", Optional(s.predicted_step.step.settling_time_s)},
                         {"rise_time_s", Optional(s.predicted_step.step.rise_time_s)}};
  return j;
}

json Numeric(const NumericModelAnalysis& n) {
  return {{"method", "central differences of the simulated plant over one control period"},
          {"operating_point", n.measured.operating_point},
          {"period_s", n.measured.period_s},
          {"Ad", Matrix(n.measured.ad)},
          {"Bd", Matrix(n.measured.bd)},
          {"A", Matrix(n.measured.a)},
          {"B", Matrix(n.measured.b)},
          {"A_minus_analytic", Matrix(n.a_minus_analytic)},
          {"B_minus_analytic", Matrix(n.b_minus_analytic)},
          {"A_max_relative_difference", n.a_max_relative_difference},
          {"B_max_relative_difference", n.b_max_relative_difference}};
}

json SpecVerdict(const LinearSpecVerdict& v, LoopUnits units) {
  json checks = json::array();
  for (const SpecCheck& c : v.checks) {
    checks.push_back(
        {{"metric", c.name}, {"value", c.value}, {"limit", c.limit}, {"passed", c.passed}});
  }
  json bands = json::object();
  if (v.disturbance_worst) {
    bands["disturbance_attenuation"] = {{"below_Hz", v.disturbance_worst->edge_Hz},
                                        {"worst_at_Hz", v.disturbance_worst->at_Hz}};
  }
  if (v.noise_worst) {
    bands["noise_attenuation"] = {{"above_Hz", v.noise_worst->edge_Hz},
                                  {"worst_at_Hz", v.noise_worst->at_Hz}};
  }
  return {{"source",
           "the scene's metrics.specs, judged as a run judges them, on the loop as it runs "
           "(sampled, linear, no saturation)"},
          {"bands", bands},
          {"steady_state_error_" + std::string(units.edge),
           units.edge_per_si * v.values.steady_state_error},
          {"checks", checks},
          {"not_judged", v.not_judged},
          {"passed", v.passed}};
}

json StateFeedback(const StateFeedbackAnalysis& sf) {
  json j;
  j["K"] = Matrix(sf.gain);
  if (sf.integral_gain) {
    j["K_I"] = *sf.integral_gain;
  } else {
    j["Nbar"] = sf.reference_gain;
  }
  if (sf.design) {
    j["designed_poles"] = ComplexList(sf.design->poles);
    j["K_sylvester"] = Matrix(sf.design->gain_sylvester);
    j["eigenvector_condition"] = sf.design->eigenvector_condition;
  }
  j["estimator"] = sf.estimator;
  if (sf.estimator == "observer") j["observer_poles"] = ComplexList(sf.observer_poles);
  j["continuous_closed_loop_poles"] = ComplexList(sf.continuous_closed_loop_poles);
  j["steady_state"] = {{"alpha", sf.steady_state.alpha},
                       {"beta_per_V", sf.steady_state.beta},
                       {"meaning",
                        "y_ss = alpha r + beta d for constant r and input voltage d, "
                        "sampled loop with the estimator, on the simulated plant"}};
  return j;
}

json Plant(const PlantAnalysis& p) {
  json j;
  j["state"] = p.state;
  j["A"] = Matrix(p.a);
  j["B"] = Matrix(p.b);
  if (p.c) j["C"] = Matrix(*p.c);
  j[p.model_key] = {{"num", p.model.num}, {"den", p.model.den}};
  if (p.j_eq_kg_m2) j["J_eq_kg_m2"] = *p.j_eq_kg_m2;
  return j;
}

}  // namespace

namespace {

// A compliant mesh's stiffnesses and mode (rigid teeth have neither), and the efficiency.
nlohmann::json ToJson(const LoadedToothMesh& l) {
  nlohmann::json j = {{"probe_torque_Nm", l.torque_Nm},
                      {"loaded_te_pp_um", 1e6 * l.loaded_te_pp_m},
                      {"mesh_efficiency", l.mesh_efficiency},
                      {"mesh_efficiency_formula", l.mesh_efficiency_formula}};
  if (l.compliance) {
    j["single_stiffness_N_per_mm_um"] = l.compliance->single_N_per_mm_um;
    j["mesh_stiffness_N_per_mm_um"] = l.compliance->mesh_N_per_mm_um;
    j["measured_mesh_stiffness_N_per_mm_um"] = l.measured_mesh_stiffness_N_per_mm_um;
    j["natural_frequency_Hz"] = l.compliance->natural_frequency_Hz;
    j["wn_dt"] = l.compliance->WnDt(l.physics_step_s);
    j["numerical_damping_ratio"] = l.compliance->NumericalDampingRatio(l.physics_step_s);
  }
  nlohmann::json te = nlohmann::json::array();
  for (const models::LoadedMeshSample& s : l.samples) {
    te.push_back({{"roll_deg", RadToDeg(s.roll_rad)},
                  {"deflection_um", 1e6 * s.deflection_m},
                  {"pairs", s.pairs}});
  }
  j["loaded_te"] = te;
  return j;
}

}  // namespace

nlohmann::json ToJson(const Analysis& a) {
  json j;
  j["scenario_file"] = a.scenario_file;
  j["plant_type"] = a.plant_type;
  j["plant"] = Plant(a.plant);
  if (a.plant.operating_point) {
    const models::MaglevOperatingPoint& op = *a.plant.operating_point;
    j["operating_point"] = {
        {"gap_m", op.gap_m}, {"current_A", op.current_A}, {"voltage_V", op.voltage_V}};
  }
  j["open_loop_poles"] = ComplexList(a.open_loop_poles);
  j["reachability_rank"] = a.reachability_rank;
  for (const ObservabilityRank& r : a.observability_ranks) {
    j["observability_rank"][r.sensor] = r.rank;
  }
  if (!a.observability_note.empty()) j["observability_note"] = a.observability_note;
  if (a.velocity_feedback) {
    json trials = json::array();
    for (const auto& t : a.velocity_feedback->trials) {
      trials.push_back({{"K", t.k},
                        {"nyquist_encirclements", t.nyquist_encirclements},
                        {"closed_loop_stable", t.closed_loop_stable}});
    }
    j["velocity_feedback"] = {{"open_loop_rhp_poles", a.velocity_feedback->open_loop_rhp_poles},
                              {"trials", trials},
                              {"can_stabilize", a.velocity_feedback->can_stabilize},
                              {"why", a.velocity_feedback->why}};
  }
  if (a.controller) j["controller_tf"] = {{"num", a.controller->num}, {"den", a.controller->den}};
  if (a.loop) j["loop"] = Loop(*a.loop);
  if (a.inner_loop) j["inner_loop"] = Loop(*a.inner_loop);
  if (a.outer_loop) j["outer_loop"] = Loop(*a.outer_loop);
  if (a.cascade) {
    j["cascade"] = {{"closed_loop_poles", ComplexList(a.cascade->closed_loop_poles)},
                    {"closed_loop_stable", a.cascade->closed_loop_stable}};
  }
  j["numeric_linearization"] = Numeric(a.numeric);
  j["sampled_loop"] = Sampled(a.sampled);
  j["specs"] = SpecVerdict(a.specs, a.units);
  if (a.state_feedback) j["state_feedback"] = StateFeedback(*a.state_feedback);
  if (a.backlash) j["backlash_limit_cycle"] = ToJson(*a.backlash);
  if (a.hunting) {
    const nlohmann::json h = ToJson(*a.hunting);
    j["hunting_cycles"] = h["hunting_cycles"];
    j["hunting_map"] = {{"available", h["available"]},
                        {"formulation", h["formulation"]},
                        {"kick_scan", h["kick_scan"]}};
  }
  for (const ToothMeshAnalysis& t : a.tooth_meshes) {
    j["meshes"][t.mesh] = {{"contact_ratio", t.contact_ratio},
                           {"play_deg", RadToDeg(t.play_rad)},
                           {"play_min_deg", RadToDeg(t.play_min_rad)},
                           {"play_max_deg", RadToDeg(t.play_max_rad)}};
    if (!t.along.empty()) {
      nlohmann::json along = nlohmann::json::array();
      for (const PlayAtAngle& p : t.along) {
        along.push_back(
            {{"driven_deg", RadToDeg(p.driven_angle_rad)}, {"play_deg", RadToDeg(p.play_rad)}});
      }
      j["meshes"][t.mesh]["play_along_revolution"] = along;
    }
    if (t.loaded) j["meshes"][t.mesh].update(ToJson(*t.loaded));
  }
  return j;
}

}  // namespace gearsim::sim
