#include "sim/study/study_report.h"

#include <fmt/format.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>

#include "sim/core/files.h"

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kRelativeAgreement = 0.2;

const nlohmann::json kNull;

const nlohmann::json& Field(const nlohmann::json& run, const char* section, const char* key) {
  if (!run.contains(section) || !run[section].contains(key)) return kNull;
  return run[section][key];
}

const nlohmann::json& Cycle(const nlohmann::json& run) {
  if (!run.contains("extra")) return kNull;
  return run["extra"]["limit_cycle"];
}

bool Found(const nlohmann::json& run) {
  const nlohmann::json& c = Cycle(run);
  return !c.is_null() && c["found"].get<bool>();
}

// A number for a table or a data file, or the placeholder for none.
std::string Num(const nlohmann::json& v, const char* missing, const char* format = "{:.6g}") {
  if (v.is_null() || !v.is_number()) return missing;
  return fmt::format(fmt::runtime(format), v.get<double>());
}

// The predicted cycle to show: the attracting one with the largest amplitude, else the first.
const nlohmann::json& PredictedCycle(const StudyRow& row) {
  if (row.prediction.is_null() || row.prediction["cycles"].empty()) return kNull;
  const nlohmann::json* best = nullptr;
  for (const auto& c : row.prediction["cycles"]) {
    if (c["stable"] && (!best || c["output_amplitude_deg"] > (*best)["output_amplitude_deg"])) {
      best = &c;
    }
  }
  return best ? *best : row.prediction["cycles"][0];
}

std::string CycleText(const nlohmann::json& run) {
  if (run.value("status", "") == "error" || run.value("status", "") == "diverged") {
    return run.value("status", "");
  }
  const nlohmann::json& c = Cycle(run);
  if (c.is_null()) return "-";
  if (!c["found"]) return c["verdict"];
  return fmt::format("{:.4g} deg @ {:.4g} Hz", c["first_harmonic_deg"].get<double>(),
                     1.0 / c["period_s"].get<double>());
}

std::string Quoted(const fs::path& p) {
  std::string q = "'";
  for (char c : p.string()) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A script's header: one terminal, then the same plot again as SVG.
std::string Plot(const std::string& name, const std::string& title, const std::string& ylabel,
                 const std::string& plot, bool log_y = false) {
  return fmt::format(
      "# gearsim study backlash: {title}. Edit and rerun with `gnuplot {name}.gp`.\n"
      "set datafile missing '?'\n"
      "set title '{title}'\nset xlabel 'play (deg)'\nset ylabel '{ylabel}'\n"
      "set grid\nset key outside right top\n{log}"
      "set terminal pngcairo noenhanced size 960,560 font 'DejaVu Sans,10'\nset output "
      "'{name}.png'\n"
      "{plot}\n"
      "set terminal svg noenhanced size 960,560 dynamic font 'DejaVu Sans,10'\nset output "
      "'{name}.svg'\n"
      "replot\n",
      fmt::arg("name", name), fmt::arg("title", title), fmt::arg("ylabel", ylabel),
      fmt::arg("plot", plot), fmt::arg("log", log_y ? "set logscale y\n" : ""));
}

}  // namespace

DfComparison CompareWithPrediction(const StudyRow& row) {
  DfComparison c;
  const nlohmann::json& run = Found(row.perturbed) ? row.perturbed : row.nominal;
  if (Found(run)) {
    c.simulated = true;
    c.sim_frequency_Hz = 1.0 / Cycle(run)["period_s"].get<double>();
    c.sim_first_harmonic_deg = Cycle(run)["first_harmonic_deg"];
  }
  const nlohmann::json& p = PredictedCycle(row);
  if (!p.is_null()) {
    c.predicted = true;
    c.df_frequency_Hz = p["frequency_Hz"];
    c.df_first_harmonic_deg = p["output_amplitude_deg"];
  }
  if (c.simulated && c.predicted) {
    c.frequency_error = (c.df_frequency_Hz - c.sim_frequency_Hz) / c.sim_frequency_Hz;
    c.amplitude_error =
        (c.df_first_harmonic_deg - c.sim_first_harmonic_deg) / c.sim_first_harmonic_deg;
    c.agrees = std::abs(c.frequency_error) <= kRelativeAgreement &&
               std::abs(c.amplitude_error) <= kRelativeAgreement;
  } else {
    c.agrees = c.simulated == c.predicted;
  }
  return c;
}

void WriteStudyReport(const StudyOptions& o, const StudyResult& result, double kick_time_s) {
  const fs::path plots = o.out / "plots";
  fs::create_directories(plots);
  std::vector<std::string> controllers;
  std::map<std::string, std::vector<const StudyRow*>> by_controller;
  for (const StudyRow& row : result.rows) {
    if (!by_controller.count(row.controller)) controllers.push_back(row.controller);
    by_controller[row.controller].push_back(&row);
  }

  // summary.csv: one row per controller and play.
  std::string csv =
      "controller,play_deg,status,reason,settling_time_s,overshoot_pct,steady_state_error_deg,"
      "iae,cycle,cycle_amplitude_deg,cycle_first_harmonic_deg,cycle_frequency_Hz,"
      "kick_deg_s,kicked_status,kicked_cycle,kicked_cycle_amplitude_deg,"
      "kicked_cycle_first_harmonic_deg,kicked_cycle_frequency_Hz,df_frequency_Hz,"
      "df_first_harmonic_deg,df_stable,df_frequency_error,df_amplitude_error,df_agrees\n";
  auto cycle_columns = [](const nlohmann::json& run) {
    const nlohmann::json& c = Cycle(run);
    if (c.is_null()) return std::string(",,,");
    const bool found = c["found"];
    return fmt::format(",{},{},{},{}", std::string(c["verdict"]),
                       found ? Num(c["amplitude_deg"], "") : "",
                       found ? Num(c["first_harmonic_deg"], "") : "",
                       found ? fmt::format("{:.6g}", 1.0 / c["period_s"].get<double>()) : "");
  };
  for (const StudyRow& row : result.rows) {
    std::string reason = row.nominal.value("reason", "");
    for (char& ch : reason) {
      if (ch == ',' || ch == '\n' || ch == '"') ch = ';';
    }
    csv += fmt::format("{},{},{},{},{},{},{},{}", row.controller, row.play_deg,
                       row.nominal.value("status", ""), reason,
                       Num(Field(row.nominal, "metrics", "settling_time_s"), ""),
                       Num(Field(row.nominal, "metrics", "overshoot_pct"), ""),
                       Num(Field(row.nominal, "metrics", "steady_state_error_deg"), ""),
                       Num(Field(row.nominal, "metrics", "iae"), ""));
    csv += cycle_columns(row.nominal);
    csv += fmt::format(",{:.6g},{}", row.kick_deg_s, row.perturbed.value("status", ""));
    csv += cycle_columns(row.perturbed);
    const DfComparison d = CompareWithPrediction(row);
    const nlohmann::json& p = PredictedCycle(row);
    csv += d.predicted ? fmt::format(",{:.6g},{:.6g},{}", d.df_frequency_Hz,
                                     d.df_first_harmonic_deg, p["stable"] ? "yes" : "no")
                       : ",,,";
    csv += d.simulated && d.predicted
               ? fmt::format(",{:.4g},{:.4g}", d.frequency_error, d.amplitude_error)
               : ",,";
    csv += fmt::format(",{}\n", d.agrees ? "yes" : "no");
  }
  WriteFileAtomically(o.out / "summary.csv", csv);

  // Data for gnuplot: per controller, one line per play.
  std::string settling, overshoot, error, amplitude, frequency;
  int color = 1;
  for (const std::string& name : controllers) {
    std::string dat =
        "# play_deg settling_s overshoot_pct sse_deg cycle_fh_deg kicked_fh_deg df_fh_deg "
        "cycle_Hz kicked_Hz df_Hz\n";
    for (const StudyRow* row : by_controller[name]) {
      const DfComparison d = CompareWithPrediction(*row);
      auto fh = [](const nlohmann::json& run) {
        return Found(run) ? Num(Cycle(run)["first_harmonic_deg"], "?") : std::string("0");
      };
      auto hz = [](const nlohmann::json& run) {
        return Found(run) ? fmt::format("{:.6g}", 1.0 / Cycle(run)["period_s"].get<double>())
                          : std::string("?");
      };
      const nlohmann::json sse = Field(row->nominal, "metrics", "steady_state_error_deg");
      dat += fmt::format("{} {} {} {} {} {} {} {} {} {}\n", row->play_deg,
                         Num(Field(row->nominal, "metrics", "settling_time_s"), "?"),
                         Num(Field(row->nominal, "metrics", "overshoot_pct"), "?"),
                         sse.is_number() ? fmt::format("{:.6g}", std::abs(sse.get<double>())) : "?",
                         fh(row->nominal), fh(row->perturbed),
                         d.predicted ? fmt::format("{:.6g}", d.df_first_harmonic_deg) : "0",
                         hz(row->nominal), hz(row->perturbed),
                         d.predicted ? fmt::format("{:.6g}", d.df_frequency_Hz) : "?");
    }
    WriteFileAtomically(plots / (name + ".dat"), dat);
    const std::string sep = settling.empty() ? "plot " : ", \\\n     ";
    auto line = [&](int column, const std::string& title, const std::string& style) {
      return fmt::format("'{}.dat' using 1:{} with {} lc {} title '{}'", name, column, style, color,
                         title);
    };
    settling += sep + line(2, name, "linespoints pt 7");
    overshoot += sep + line(3, name, "linespoints pt 7");
    error += sep + line(4, name, "linespoints pt 7");
    amplitude += sep + line(5, name + " (as run)", "linespoints pt 7") + ", \\\n     " +
                 line(6, name + " (kicked)", "linespoints pt 6 dt 2") + ", \\\n     " +
                 line(7, name + " (DF)", "lines dt 3 lw 2");
    frequency += sep + line(8, name + " (as run)", "points pt 7") + ", \\\n     " +
                 line(9, name + " (kicked)", "points pt 6") + ", \\\n     " +
                 line(10, name + " (DF)", "lines dt 3 lw 2");
    ++color;
  }
  std::map<std::string, std::string> scripts = {
      {"settling_time", Plot("settling_time", "Settling time vs play", "t_s (s)", settling)},
      {"overshoot", Plot("overshoot", "Overshoot vs play", "overshoot (%)", overshoot)},
      {"steady_state_error",
       Plot("steady_state_error", "Steady-state error vs play", "|e_ss| (deg)", error)},
      {"limit_cycle_amplitude",
       Plot("limit_cycle_amplitude",
            "Limit cycle: first harmonic of the load angle (0 = none), simulated and DF",
            "amplitude (deg)", amplitude)},
      {"limit_cycle_frequency",
       Plot("limit_cycle_frequency", "Limit cycle frequency, simulated and DF", "frequency (Hz)",
            frequency, true)},
  };
  // Step overlays: a handful of plays per controller.
  for (const std::string& name : controllers) {
    const auto& rows = by_controller[name];
    std::vector<std::size_t> picks;
    for (std::size_t k = 0; k < 5; ++k) {
      const std::size_t i = rows.size() == 1 ? 0 : k * (rows.size() - 1) / 4;
      if (picks.empty() || picks.back() != i) picks.push_back(i);
    }
    std::string plot;
    for (std::size_t i : picks) {
      const StudyRow& row = *rows[i];
      if (!row.nominal.contains("extra")) continue;
      std::string trace;
      for (const auto& p : row.nominal["extra"]["step_trace"]) {
        trace += fmt::format("{:.6g} {:.9g}\n", p[0].get<double>(), p[1].get<double>());
      }
      const std::string file = fmt::format("step_{}_{}.dat", name, row.play_deg);
      WriteFileAtomically(plots / file, trace);
      plot += fmt::format("{}'{}' using 1:2 with lines lw 1.5 title '{} deg'",
                          plot.empty() ? "plot " : ", \\\n     ", file, row.play_deg);
    }
    if (plot.empty()) continue;
    std::string script = Plot("step_" + name, "Step response of " + name + " for several plays",
                              "load angle (deg)", plot);
    script.replace(script.find("set xlabel 'play (deg)'"), 23,
                   "set xlabel 'time after the step (s)'");
    scripts["step_" + name] = script;
  }
  std::string plot_problem;
  fs::remove(plots / "gnuplot.log");  // gnuplot's notes (e.g. a series with no points)
  for (const auto& [name, script] : scripts) {
    WriteFileAtomically(plots / (name + ".gp"), script);
    const std::string command =
        fmt::format("cd {} && gnuplot {}.gp >> gnuplot.log 2>&1", Quoted(plots), Quoted(name));
    const int status = std::system(command.c_str());
    if (status != 0 && plot_problem.empty()) {
      plot_problem = WIFEXITED(status) && WEXITSTATUS(status) == 127
                         ? "gnuplot was not found on PATH (apt-get install gnuplot-nox)"
                         : fmt::format("gnuplot failed on {}.gp", name);
      std::cerr << "warning: " << plot_problem << "; the scripts and data are in " << plots << "\n";
    }
  }

  // report.md
  std::string md = "# Backlash study\n\n";
  if (!o.command_line.empty()) md += fmt::format("Made by `{}`.\n\n", o.command_line);
  md += fmt::format(
      "Play swept in `plant.meshes.{}.backlash_deg` from {} to {} deg ({} values) for {} "
      "controller{}. Every point runs twice: as the scene is, and with a load kick at t = {} s "
      "(an angular impulse on the load side, {} to {} deg/s with a random sign, seed {}), because "
      "a hunting cycle can coexist with a rest state. Limit cycles are looked for in the last {} s "
      "of each run (half peak-to-peak at least 1e-4 deg, regular periods, not decaying); the "
      "amplitudes below are the first harmonic of the load angle.\n\n",
      o.mesh, o.play_deg.front(), o.play_deg.back(), o.play_deg.size(), controllers.size(),
      controllers.size() == 1 ? "" : "s", kick_time_s, 0.5 * o.kick_deg_s, o.kick_deg_s, o.seed,
      o.window_s);
  if (!result.rows.empty() && !result.rows.back().prediction.is_null()) {
    md += fmt::format("Describing function: {}.\n\n",
                      result.rows.back().prediction.value("formulation", ""));
  }
  if (plot_problem.empty()) {
    md +=
        "![settling time](plots/settling_time.png)\n![overshoot](plots/overshoot.png)\n"
        "![steady-state error](plots/steady_state_error.png)\n"
        "![limit cycle amplitude](plots/limit_cycle_amplitude.png)\n"
        "![limit cycle frequency](plots/limit_cycle_frequency.png)\n";
    for (const std::string& name : controllers) {
      md += fmt::format("![step responses of {0}](plots/step_{0}.png)\n", name);
    }
    md += "\n";
  } else {
    md += fmt::format("Plots not drawn: {}. The gnuplot scripts and data are in plots/.\n\n",
                      plot_problem);
  }
  for (const std::string& name : controllers) {
    md += fmt::format(
        "## {}\n\n`{}`\n\n| play (deg) | t_s (s) | overshoot (%) | e_ss (deg) | cycle as run | "
        "cycle after the kick | DF prediction | DF error (f, A) "
        "|\n|---|---|---|---|---|---|---|---|\n",
        name, by_controller[name].front()->scene);
    int agree = 0, total = 0;
    for (const StudyRow* row : by_controller[name]) {
      const DfComparison d = CompareWithPrediction(*row);
      const std::string prediction =
          d.predicted
              ? fmt::format("{:.4g} deg @ {:.4g} Hz", d.df_first_harmonic_deg, d.df_frequency_Hz)
          : row->prediction.is_null() ? "-"
          : !row->prediction.value("available", false)
              ? "n/a: " + row->prediction.value("formulation", "")
              : "no intersection";
      const std::string errors = d.simulated && d.predicted
                                     ? fmt::format("{:+.0f} %, {:+.0f} %", 100 * d.frequency_error,
                                                   100 * d.amplitude_error)
                                     : (d.agrees ? "both none" : "one side none");
      md +=
          fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", row->play_deg,
                      Num(Field(row->nominal, "metrics", "settling_time_s"), "never", "{:.4f}"),
                      Num(Field(row->nominal, "metrics", "overshoot_pct"), "-", "{:.3f}"),
                      Num(Field(row->nominal, "metrics", "steady_state_error_deg"), "-", "{:.3g}"),
                      CycleText(row->nominal), CycleText(row->perturbed), prediction, errors);
      if (row->play_deg > 0.0) {
        ++total;
        agree += d.agrees;
      }
    }
    // The spread of the prediction's errors where both sides have a cycle.
    double ratio_lo = 1e300, ratio_hi = 0.0, error_lo = 1e300, error_hi = -1e300;
    for (const StudyRow* row : by_controller[name]) {
      const DfComparison d = CompareWithPrediction(*row);
      if (!d.simulated || !d.predicted) continue;
      ratio_lo = std::min(ratio_lo, d.df_frequency_Hz / d.sim_frequency_Hz);
      ratio_hi = std::max(ratio_hi, d.df_frequency_Hz / d.sim_frequency_Hz);
      error_lo = std::min(error_lo, 100 * d.amplitude_error);
      error_hi = std::max(error_hi, 100 * d.amplitude_error);
    }
    if (ratio_hi > 0.0) {
      md += fmt::format(
          "\nWhere both have a cycle: predicted / simulated frequency {:.3g} to {:.3g}, amplitude "
          "error {:+.1f} % to {:+.1f} %.",
          ratio_lo, ratio_hi, error_lo, error_hi);
    }
    md += fmt::format(
        "\nDescribing function against the simulation ({} values with play): {}.\n\n", total,
        agree == total
            ? fmt::format("they agree (within {:.0f} %) at all of them", 100 * kRelativeAgreement)
        : agree == 0 ? "**they disagree at every one** (more than 20 % off in frequency or "
                       "amplitude, or only one side has a cycle)"
                     : fmt::format("**they disagree at {} of them**", total - agree));
  }
  bool disagreement = false, rigid = false;
  for (const StudyRow& row : result.rows) {
    disagreement |= row.play_deg > 0.0 && !CompareWithPrediction(row).agrees;
    rigid |= row.prediction.value("formulation", "").find("rigid") != std::string::npos;
  }
  if (disagreement && rigid) {
    md +=
        "Why they disagree: the describing function assumes the gap swings sinusoidally and "
        "just touches the flanks (A -> b/2 for rigid contact), and its rigid limit is the same "
        "for any restitution. In the simulation the teeth meet in plastic impacts (e = 0): the "
        "load crosses the gap at constant speed and stops dead at each flank, a triangle wave "
        "whose timing the dropped harmonics carry. The amplitude, which scales with the play on "
        "both sides, comes out close; the frequency does not. With a restitution towards 1, or "
        "a soft elastic contact, the simulated cycle moves onto the prediction "
        "(tests/sim/backlash_prediction_test.cc checks the soft contact).\n\n";
  }
  md += fmt::format("Worst case: {}.{}\n", result.worst_case,
                    result.worst_video ? " Video: [worst.mp4](worst.mp4)." : "");
  WriteFileAtomically(o.out / "report.md", md);
}

}  // namespace gearsim::sim
