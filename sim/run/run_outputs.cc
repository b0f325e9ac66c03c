#include "sim/run/run_outputs.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

#include "sim/core/files.h"
#include "sim/core/hash.h"
#include "sim/core/units.h"
#include "sim/core/version.h"
#include "sim/scenario/plant_descriptor.h"
#include "sim/scenario/scenario_record.h"

namespace gearsim::sim {
namespace {

nlohmann::json ToJson(const YAML::Node& node) {
  if (node.IsMap()) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& entry : node) object[entry.first.Scalar()] = ToJson(entry.second);
    return object;
  }
  if (node.IsSequence()) {
    nlohmann::json array = nlohmann::json::array();
    for (const auto& item : node) array.push_back(ToJson(item));
    return array;
  }
  if (!node.IsScalar()) return nullptr;
  const std::string& text = node.Scalar();
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  return text;
}

// Every recorded signal is finite, but a sum over a long run can still exceed a double: such a
// metric says "overflow", where JSON would turn it into null, the "never" (not reached) of
// Optional.
nlohmann::json Value(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json("overflow");
}

nlohmann::json Optional(const std::optional<double>& value) {
  return value ? Value(*value) : nlohmann::json(nullptr);
}

// The input hash of a recorded scenario, from its tree as JSON: the same record the YAML text
// says, a tenth of the cost of emitting that text (a batch's parent hashes every point it plans).
std::string HashOfRecord(const nlohmann::json& record) {
  return HashText(record.dump() + "\ngearsim " + Version());
}

}  // namespace

nlohmann::json ScenarioJson(const ScenarioConfig& config) {
  return ToJson(RecordScenarioTree(config));
}

YAML::Node ScenarioTreeOf(const nlohmann::json& scenario) {
  if (scenario.is_object()) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& [key, value] : scenario.items()) map[key] = ScenarioTreeOf(value);
    return map;
  }
  if (scenario.is_array()) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const nlohmann::json& item : scenario) list.push_back(ScenarioTreeOf(item));
    return list;
  }
  if (scenario.is_number()) {
    // ToJson made every number a double; an integer key (a seed, a tooth count) reads an integer.
    constexpr double kExactIntegers = 9007199254740992.0;  // 2^53
    const double value = scenario.get<double>();
    if (value == std::trunc(value) && std::abs(value) < kExactIntegers)
      return YAML::Node(fmt::format("{}", static_cast<long long>(value)));
    return YAML::Node(fmt::format("{}", value));
  }
  if (scenario.is_string()) return YAML::Node(scenario.get<std::string>());
  return YAML::Node(scenario.dump());  // true, false, null: as JSON spells them
}

std::string InputHash(const ScenarioConfig& config) { return HashOfRecord(ScenarioJson(config)); }

nlohmann::json MetricsJson(const ScenarioConfig& config, const RunResult& result) {
  const Metrics& m = result.metrics;
  const LoopUnits u = UnitsOf(config.plant);
  const std::string edge = u.edge;
  nlohmann::json j;
  j["rise_time_s"] = Optional(m.rise_time_s);
  j["settling_time_s"] = Optional(m.settling_time_s);
  j["settling_band_" + edge] = Value(u.edge_per_si * m.settling_band);
  j["overshoot_pct"] = Value(m.overshoot_pct);
  j["steady_state_error_" + edge] = Value(u.edge_per_si * m.steady_state_error);
  j["resolution_" + edge] = Value(u.edge_per_si * m.resolution);
  if (m.raw_overshoot_pct) j["raw_overshoot_pct"] = Value(*m.raw_overshoot_pct);
  if (m.raw_steady_state_error) {
    j["raw_steady_state_error_" + edge] = Value(u.edge_per_si * *m.raw_steady_state_error);
  }
  j["iae"] = Value(m.iae);
  j["ise"] = Value(m.ise);
  j["itae"] = Value(m.itae);
  j["control_energy_V2_s"] = Value(m.control_energy_V2_s);
  j["saturation_time_s"] = Value(m.saturation_time_s);
  j["peak_current_A"] = Value(m.peak_current_A);
  j["disturbance_output_amplitude_" + edge] =
      m.disturbance_output_amplitude ? Value(u.edge_per_si * *m.disturbance_output_amplitude)
                                     : nlohmann::json(nullptr);
  j["disturbance_attenuation"] = Optional(m.disturbance_attenuation);
  j["noise_output_amplitude_" + edge] = m.noise_output_amplitude
                                            ? Value(u.edge_per_si * *m.noise_output_amplitude)
                                            : nlohmann::json(nullptr);
  j["noise_attenuation"] = Optional(m.noise_attenuation);
  // Only with a hunting spec: other records stay as they were.
  if (m.hunting) {
    j["hunting_pp_deg"] = Value(m.hunting->peak_to_peak);
    j["hunting_verdict"] = m.hunting->verdict;
    j["hunting_period_s"] = m.hunting->found ? Value(m.hunting->period_s) : nlohmann::json(nullptr);
  }
  const std::string si = u.si;
  j["units"] = {{"iae", si + " s"},
                {"ise", si + "^2 s"},
                {"itae", si + " s^2"},
                {"disturbance_attenuation", si + " per V"},
                {"noise_attenuation", si + " per " + si}};
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : result.events) events.push_back({{"time_s", e.time_s}, {"event", e.what}});
  j["events"] = events;
  nlohmann::json checks = nlohmann::json::array();
  for (const SpecCheck& c : m.checks) {
    checks.push_back(
        {{"metric", c.name},
         // A check's value is infinite when the metric was never reached (no settling).
         {"value", std::isinf(c.value) ? nlohmann::json(nullptr) : Value(c.value)},
         {"limit", c.limit},
         {"passed", c.passed}});
  }
  j["specs"] = checks;
  j["passed"] = m.passed;
  j["physics_steps"] = result.physics_steps;
  for (const ToothMeshReport& t : result.tooth_meshes) {
    const MeshGeometry& g = t.geometry;
    j["tooth_meshes"][models::kMeshNames[static_cast<int>(t.mesh)]] = {
        {"play_computed_rad", g.play_at_driven_rad},
        {"play_measured_rad", t.measured.play_rad()},
        {"measured_stops_rad", {t.measured.lower_rad, t.measured.upper_rad}},
        {"circumferential_backlash_m", g.circumferential_backlash_m},
        {"normal_backlash_m", g.normal_backlash_m},
        {"nominal_centre_distance_m", g.nominal_centre_distance_m},
        {"centre_distance_m", g.centre_distance_m},
        {"operating_pressure_angle_rad", g.operating_pressure_angle_rad},
        {"contact_ratio", g.contact_ratio}};
    if (t.computed_range && t.measured_range) {  // manufacturing errors: the play moves
      auto& entry = j["tooth_meshes"][models::kMeshNames[static_cast<int>(t.mesh)]];
      entry["play_along_revolution"] = {
          {"computed_min_rad", t.computed_range->min_rad},
          {"computed_max_rad", t.computed_range->max_rad},
          {"computed_min_at_driven_rad", t.computed_range->min_at_rad},
          {"measured_min_rad", t.measured_range->min_rad},
          {"measured_max_rad", t.measured_range->max_rad},
          {"measured_min_at_driven_rad", t.measured_range->min_at_rad}};
    }
    if (t.compliance) {
      j["tooth_meshes"][models::kMeshNames[static_cast<int>(t.mesh)]]["compliance"] = {
          {"single_stiffness_N_per_mm_um", t.compliance->single_N_per_mm_um},
          {"mesh_stiffness_N_per_mm_um", t.compliance->mesh_N_per_mm_um},
          {"natural_frequency_Hz", t.compliance->natural_frequency_Hz},
          {"wn_dt", t.compliance->WnDt(config.time.physics_step_s)},
          {"numerical_damping_ratio",
           t.compliance->NumericalDampingRatio(config.time.physics_step_s)}};
    }
  }
  j["scenario_file"] = config.source_file;
  // Emitted once: the recorded scenario and its hash.
  j["scenario"] = ScenarioJson(config);
  j["gearsim_version"] = Version();
  j["input_hash"] = HashOfRecord(j["scenario"]);
  return j;
}

void WriteRunOutputs(const std::filesystem::path& dir, const ScenarioConfig& config,
                     const RunResult& result) {
  std::filesystem::create_directories(dir);
  std::ostringstream csv;
  result.recorder.WriteCsv(csv);
  WriteFileAtomically(dir / "timeseries.csv", csv.str());
  WriteFileAtomically(dir / "metrics.json", MetricsJson(config, result).dump(2) + "\n");
}

std::string MeshModeText(const models::MeshCompliance& c, double physics_step_s) {
  const std::string mode = fmt::format(
      "mesh mode {:.4g} Hz, w_n dt {:.3g}: ", c.natural_frequency_Hz, c.WnDt(physics_step_s));
  if (c.Resolves(physics_step_s)) {
    return mode + fmt::format(
                      "resolved (the implicit contact adds a damping ratio of {:.2g} to "
                      "the mesh's {:.2g})",
                      c.NumericalDampingRatio(physics_step_s), c.damping_ratio);
  }
  return mode + fmt::format(
                    "the implicit contact adds a damping ratio of {:.2g} to the mesh's {:.2g}, "
                    "the statics exact; physics_step_s <= {:.2g} resolves it (docs/model.md, "
                    "\"Tooth compliance\")",
                    c.NumericalDampingRatio(physics_step_s), c.damping_ratio, c.ResolvingStep_s());
}

std::string Summary(const ScenarioConfig& config, const RunResult& result) {
  const Metrics& m = result.metrics;
  const LoopUnits u = UnitsOf(config.plant);
  auto seconds = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.4f} s", *v) : std::string(kNever);
  };
  std::string out = fmt::format("scenario   {}{}\n", config.source_file,
                                config.name.empty() ? "" : " (" + config.name + ")");
  out += fmt::format("rise time  {}   (10-90 %)\n", seconds(m.rise_time_s));
  out += fmt::format("settling   {}   (band +-{:.4g} {})\n", seconds(m.settling_time_s),
                     u.edge_per_si * m.settling_band, u.edge);
  out += fmt::format("overshoot  {:.3f} %\n", m.overshoot_pct);
  out += fmt::format("ss error   {:.5f} {}\n", u.edge_per_si * m.steady_state_error, u.edge);
  out += fmt::format(
      "IAE {:.5g} {} s   ISE {:.5g} {}^2 s   saturated {:.3f} s   peak current {:.3f} A\n", m.iae,
      u.si, m.ise, u.si, m.saturation_time_s, m.peak_current_A);
  for (const auto& e : result.events)
    out += fmt::format("event      {} at t = {:.5f} s\n", e.what, e.time_s);
  if (const models::GearTrainParams* train = DescriptorOf(config).GearTrain(config)) {
    for (models::Mesh mesh : {models::Mesh::kMotorLoad, models::Mesh::kLoadSensor}) {
      const double wn_dt = train->ElasticWnDt(mesh, config.time.physics_step_s);
      if (wn_dt == 0.0) continue;
      out += fmt::format(
          "elastic    {}: w_n dt = {:.3g} (accurate to about 0.1 % of a hunting period up to {}, "
          "stable below 1)\n",
          models::kMeshNames[static_cast<int>(mesh)], wn_dt, models::kAccurateElasticWnDt);
    }
  }
  for (const ToothMeshReport& t : result.tooth_meshes) {
    const MeshGeometry& g = t.geometry;
    out += fmt::format(
        "teeth      {}: play {:.4f} deg computed{}, {:.4f} deg measured (backlash {:.2f} um on the "
        "operating pitch circle; a = {:.4f} mm, alpha_w = {:.3f} deg, contact ratio {:.3f})\n",
        models::kMeshNames[static_cast<int>(t.mesh)], RadToDeg(g.play_at_driven_rad),
        t.computed_range ? " for exact wheels" : "", RadToDeg(t.measured.play_rad()),
        1e6 * g.circumferential_backlash_m, MToMm(g.centre_distance_m),
        RadToDeg(g.operating_pressure_angle_rad), g.contact_ratio);
    if (t.computed_range && t.measured_range) {
      out += fmt::format(
          "teeth      {}: play along the revolution {:.4f} to {:.4f} deg computed from the wheels' "
          "errors (tightest at {:.1f} deg of the driven wheel), {:.4f} to {:.4f} deg measured "
          "(where the run starts: {:.4f} deg)\n",
          models::kMeshNames[static_cast<int>(t.mesh)], RadToDeg(t.computed_range->min_rad),
          RadToDeg(t.computed_range->max_rad), RadToDeg(t.computed_range->min_at_rad),
          RadToDeg(t.measured_range->min_rad), RadToDeg(t.measured_range->max_rad),
          RadToDeg(t.measured.play_rad()));
    }
    if (t.compliance) {
      out += fmt::format(
          "teeth      {}: compliant, c' {:.4g} and c_gamma_alpha {:.4g} N/(mm um); {}\n",
          models::kMeshNames[static_cast<int>(t.mesh)], t.compliance->single_N_per_mm_um,
          t.compliance->mesh_N_per_mm_um, MeshModeText(*t.compliance, config.time.physics_step_s));
    }
  }
  if (m.disturbance_attenuation) {
    out += fmt::format("input tone at the output  {:.4g} {} ({:.4g} {} per V)\n",
                       u.edge_per_si * *m.disturbance_output_amplitude, u.edge,
                       *m.disturbance_attenuation, u.si);
  }
  if (m.noise_attenuation) {
    out += fmt::format("sensor-noise tone at the output  {:.4g} {} (attenuation {:.3g})\n",
                       u.edge_per_si * *m.noise_output_amplitude, u.edge, *m.noise_attenuation);
  }
  if (m.hunting) {
    out += fmt::format(
        "hunting    {:.4g} deg peak to peak over the last {:.4g} s ({}{})\n",
        m.hunting->peak_to_peak,
        HuntingWindow_s(config.metrics, config.time.duration_s, config.reference.step_time_s()),
        m.hunting->verdict,
        m.hunting->found ? fmt::format(", period {:.4g} s", m.hunting->period_s) : std::string());
  }
  for (const SpecCheck& c : m.checks) {
    out += SpecCheckLine(c, c.passed ? "PASS" : "FAIL") + "\n";
  }
  if (!m.checks.empty()) out += fmt::format("overall    {}\n", m.passed ? "PASS" : "FAIL");
  return out;
}

}  // namespace gearsim::sim
