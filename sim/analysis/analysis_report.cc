// `gearsim analyze`: the typed analysis as a report for a person.

#include <fmt/format.h>

#include "sim/analysis/analysis.h"
#include "sim/core/units.h"
#include "sim/run/run_outputs.h"

namespace gearsim::sim {
namespace {

std::string PoleText(const Poles& poles) {
  std::string out;
  for (const auto& p : poles) {
    out += p.imag() == 0.0 ? fmt::format("{:.5g}  ", p.real())
                           : fmt::format("{:.5g}{:+.5g}j  ", p.real(), p.imag());
  }
  return out;
}

std::string MatrixText(const Eigen::MatrixXd& m) {
  std::string out = "[";
  for (int i = 0; i < m.rows(); ++i) {
    out += i ? "; " : "";
    for (int k = 0; k < m.cols(); ++k) out += fmt::format("{}{:.6g}", k ? ", " : "", m(i, k));
  }
  return out + "]";
}

std::string MarginText(const controllers::Margins& margins) {
  std::string out;
  for (const auto& c : margins.gain_crossovers) {
    out += fmt::format("  gain crossover  {:.5g} rad/s, phase margin {:.4g} deg\n",
                       c.frequency_rad_s, RadToDeg(c.margin));
  }
  for (const auto& c : margins.phase_crossovers) {
    out += fmt::format("  phase crossover {:.5g} rad/s, gain margin {:.4g} ({:.3g} dB)\n",
                       c.frequency_rad_s, c.margin, 20.0 * std::log10(c.margin));
  }
  return out;
}

std::string LoopText(const std::string& name, const LoopAnalysis& loop) {
  std::string out = fmt::format("{}:\n", name) + MarginText(loop.margins);
  out += fmt::format("  closed-loop poles {}\n  closed loop {}\n", PoleText(loop.closed_loop_poles),
                     loop.closed_loop_stable ? "stable" : "UNSTABLE");
  out += fmt::format(
      "  Nyquist: {} counter-clockwise encirclement(s) of -1, {} open-loop RHP pole(s)\n",
      loop.nyquist_encirclements, loop.open_loop_rhp_poles);
  for (const auto& band : loop.stable_gain_bands) {
    out +=
        fmt::format("  stable for loop gain factors k in [{:.5g}, {:.5g}]\n", band.low, band.high);
  }
  return out;
}

std::string Seconds(const std::optional<double>& v) {
  return v ? fmt::format("{:.4f} s", *v) : std::string(kNever);
}

// The plant: its operating point, the analytic and the measured model, poles and ranks.
std::string PlantText(const Analysis& a) {
  std::string out;
  if (a.plant.operating_point) {
    out += fmt::format("operating point  h_eq = {:.6g} m, i_eq = {:.6g} A, V = {:.4g} V\n",
                       a.plant.operating_point->gap_m, a.plant.operating_point->current_A,
                       a.plant.operating_point->voltage_V);
  }
  out += fmt::format("analytic model   A = {}  B = {}\n", MatrixText(a.plant.a),
                     MatrixText(a.plant.b));
  out += fmt::format(
      "numeric model    A = {}  B = {}\n  (the simulation, {}; largest difference from the "
      "analytic model: A {:.3g}, B {:.3g} relative)\n",
      MatrixText(a.numeric.measured.a), MatrixText(a.numeric.measured.b),
      a.numeric.measured.operating_point, a.numeric.a_max_relative_difference,
      a.numeric.b_max_relative_difference);
  out += fmt::format("open-loop poles  {}\n", PoleText(a.open_loop_poles));
  out += fmt::format("reachability rank {}\n", a.reachability_rank);
  for (const ObservabilityRank& r : a.observability_ranks) {
    out += fmt::format("observability rank with {}: {}\n", r.sensor, r.rank);
  }
  if (!a.observability_note.empty()) out += fmt::format("  ({})\n", a.observability_note);
  if (a.velocity_feedback) {
    out += fmt::format("velocity feedback v = K h' can stabilize it: {}\n  ({})\n",
                       a.velocity_feedback->can_stabilize ? "yes" : "no", a.velocity_feedback->why);
  }
  return out;
}

// The loop as it runs, sampled at the control period.
std::string SampledLoopText(const Analysis& a) {
  std::string out;
  const SampledLoopAnalysis& s = a.sampled;
  out += fmt::format("sampled loop (as it runs, Ts = {:g} s):\n", s.period_s);
  if (s.margins) out += MarginText(*s.margins);
  out += fmt::format(
      "  closed-loop z-poles: largest |z| = {:.6g}, {}\n  s-equivalents ln(z)/Ts: {}\n",
      s.largest_z_pole_magnitude, s.stable ? "stable" : "UNSTABLE", PoleText(s.s_equivalents));
  out += fmt::format(
      "  predicted step (no saturation, no d): overshoot {:.3f} %, settling {} (band +-{:g} %), "
      "rise {}\n",
      s.predicted_step.step.overshoot_pct, Seconds(s.predicted_step.step.settling_time_s),
      100.0 * s.band_fraction, Seconds(s.predicted_step.step.rise_time_s));
  return out;
}

// The gains, the observer and the steady state of a state-feedback loop.
std::string StateFeedbackText(const Analysis& a) {
  std::string out;
  if (a.state_feedback) {
    const StateFeedbackAnalysis& sf = *a.state_feedback;
    out += fmt::format("state feedback: K = {}{}, estimator {}\n", MatrixText(sf.gain),
                       sf.integral_gain ? fmt::format(", K_I = {:.6g}", *sf.integral_gain)
                                        : fmt::format(", Nbar = {:.6g}", sf.reference_gain),
                       sf.estimator);
    if (!sf.observer_poles.empty())
      out += fmt::format("  observer poles {}\n", PoleText(sf.observer_poles));
    out += fmt::format("  continuous closed-loop poles (ideal state) {}\n",
                       PoleText(sf.continuous_closed_loop_poles));
    out += fmt::format("  steady state y_ss = {:.10g} r + {:.6g} d (d in V)\n",
                       sf.steady_state.alpha, sf.steady_state.beta);
  }
  return out;
}

// The play's cycles: the describing function's, and the exact map's hunting cycles.
std::string PlayText(const Analysis& a) {
  std::string out;
  if (a.backlash) {
    out += fmt::format("backlash limit cycle (describing function): {}\n", a.backlash->note);
    if (a.backlash->available && a.backlash->cycles.empty())
      out += "  no intersection: no cycle predicted\n";
    for (const PredictedCycle& c : a.backlash->cycles) {
      out += fmt::format("  {:.4g} Hz, load-angle first harmonic {:.4g} deg, gap {:.4g} deg ({})\n",
                         c.frequency_Hz, RadToDeg(c.output_amplitude_rad),
                         RadToDeg(c.gap_amplitude_rad), c.stable ? "attracting" : "repelling");
    }
  }
  if (a.hunting) {
    out += fmt::format("hunting cycles (exact one-period map): {}\n", a.hunting->note);
    int undecided = 0;
    double undecided_pp = 0.0;
    for (const KickOutcome& k : a.hunting->kicks) {
      if (k.cycle != KickOutcome::kUndecided) continue;
      ++undecided;
      undecided_pp = std::max(undecided_pp, k.late_pp_rad);
    }
    if (a.hunting->available && a.hunting->cycles.empty() && undecided == 0)
      out += "  every kick of the scan ends at rest\n";
    if (undecided > 0) {
      out += fmt::format(
          "  {} of {} starts still moving irregularly when watched (undecided), up to {:.5g} deg "
          "peak to peak\n",
          undecided, a.hunting->kicks.size(), RadToDeg(undecided_pp));
    }
    for (std::size_t i = 0; i < a.hunting->cycles.size(); ++i) {
      const HuntingCycle& c = a.hunting->cycles[i];
      int kicks = 0;
      for (const KickOutcome& k : a.hunting->kicks) kicks += k.cycle == static_cast<int>(i);
      out += fmt::format(
          "  {}: period {:.6g} s{}, {:.5g} deg peak to peak (first harmonic {:.4g} deg), {:.3g} "
          "impacts a period, {}{}; {} of {} {} end on it\n",
          i, c.period_s,
          c.locked ? fmt::format(" ({} control periods)", c.period_control_steps)
                   : std::string(" (not locked: an invariant curve)"),
          RadToDeg(c.pp_rad), RadToDeg(c.first_harmonic_rad), c.impacts_per_period,
          c.stable ? "stable" : "unstable",
          c.multipliers.empty()
              ? std::string()
              : fmt::format(", largest multiplier {:.4g}", std::abs(c.multipliers.front())),
          kicks, a.hunting->kicks.size(),
          a.hunting->kicks.back().step_rad != 0.0 ? "starts" : "kicks");
    }
  }
  return out;
}

// The scene's specs judged on the linear model.
std::string SpecsText(const Analysis& a) {
  std::string out;
  if (!a.specs.checks.empty() || !a.specs.not_judged.empty()) {
    out +=
        "the scene's specs on the linear model (sampled, no saturation), as a run judges them:\n";
  }
  for (const SpecCheck& c : a.specs.checks) {
    out += "  " + SpecCheckLine(c, c.passed ? "met" : "NOT met");
    // A band's worst case: where it is, and over which band.
    if (c.name == "disturbance_attenuation" && a.specs.disturbance_worst) {
      out += fmt::format("  (the largest |y/d| over (0, {:g}] Hz, at {:.4g} Hz)",
                         a.specs.disturbance_worst->edge_Hz, a.specs.disturbance_worst->at_Hz);
    }
    if (c.name == "noise_attenuation" && a.specs.noise_worst) {
      out += fmt::format("  (the largest |y/n| from {:g} Hz to Nyquist, at {:.4g} Hz)",
                         a.specs.noise_worst->edge_Hz, a.specs.noise_worst->at_Hz);
    }
    if (c.name == "hunting_pp_deg") {
      out += "  (the exact map: the largest cycle, or late swing, of the scan's starts)";
    }
    out += "\n";
  }
  for (const std::string& why : a.specs.not_judged) out += fmt::format("  not judged: {}\n", why);
  return out;
}

// The loaded-mesh probe's findings beside the model's and the textbook's.
std::string LoadedMeshText(const LoadedToothMesh& l) {
  std::string out = fmt::format(
      "  under {:.4g} N m at the load gear (the motor's stall torque): static TE {:.4g} um peak "
      "to peak\n",
      l.torque_Nm, 1e6 * l.loaded_te_pp_m);
  if (l.compliance) {
    out += fmt::format(
        "  stiffness c' {:.4g}, c_gamma_alpha {:.4g} N/(mm um) (ISO 6336-1), {:.4g} measured\n  "
        "{}\n",
        l.compliance->single_N_per_mm_um, l.compliance->mesh_N_per_mm_um,
        l.measured_mesh_stiffness_N_per_mm_um, MeshModeText(*l.compliance, l.physics_step_s));
  }
  return out + fmt::format("  efficiency {:.5f} measured, {:.5f} = 1 - mu H_v\n", l.mesh_efficiency,
                           l.mesh_efficiency_formula);
}

}  // namespace

std::string AnalysisReport(const Analysis& a) {
  std::string out = fmt::format("analysis of {} ({})\n", a.scenario_file, a.plant_type);
  out += PlantText(a);
  if (a.loop) out += LoopText("loop", *a.loop);
  if (a.inner_loop) out += LoopText("inner_loop", *a.inner_loop);
  if (a.outer_loop) out += LoopText("outer_loop", *a.outer_loop);
  out += SampledLoopText(a) + StateFeedbackText(a) + PlayText(a);
  for (const ToothMeshAnalysis& t : a.tooth_meshes) {
    out += fmt::format("tooth mesh {}: contact ratio {:.4f}, play {:.4f} deg", t.mesh,
                       t.contact_ratio, RadToDeg(t.play_rad));
    out += t.play_min_rad < t.play_max_rad
               ? fmt::format(
                     " for exact wheels, {:.4f} to {:.4f} deg along the revolution "
                     "(the wheels' runout)\n",
                     RadToDeg(t.play_min_rad), RadToDeg(t.play_max_rad))
               : "\n";
    if (t.loaded) out += LoadedMeshText(*t.loaded);
  }
  if (a.cascade) {
    out += fmt::format("cascade closed loop: {}, poles {}\n",
                       a.cascade->closed_loop_stable ? "stable" : "UNSTABLE",
                       PoleText(a.cascade->closed_loop_poles));
  }
  return out + SpecsText(a);
}

}  // namespace gearsim::sim
