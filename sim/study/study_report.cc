#include "sim/study/study_report.h"

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <map>

#include "sim/core/files.h"
#include "sim/core/text.h"
#include "sim/core/units.h"
#include "sim/report/gnuplot.h"
#include "sim/report/html_report.h"
#include "sim/report/markdown.h"
#include "sim/study/cycle_map_report.h"
#include "sim/study/map_comparison.h"

namespace gearsim::sim {

std::string GnuplotScript(const std::string& name, const std::string& title,
                          const std::string& xlabel, const std::string& ylabel,
                          const std::string& plot, const std::string& axes, bool log_y) {
  GnuplotFigure figure;
  figure.name = name;
  figure.comment = fmt::format(
      "# gearsim study backlash: {}. Edit and rerun with `gnuplot {}.gp`.\n", title, name);
  figure.settings = fmt::format(
      "set datafile missing '?'\n"
      "set title '{}'\nset xlabel '{}'\nset ylabel '{}'\n"
      "set grid\nset key outside right top\n{}{}",
      title, xlabel, ylabel, axes, log_y ? "set logscale y\n" : "");
  figure.body = plot + "\n";
  return FigureScript(figure);
}

namespace {

namespace fs = std::filesystem;
// The describing function agrees with a simulated cycle when both its frequency and its
// first-harmonic amplitude are within this fraction.
constexpr double kRelativeAgreement = 0.2;

// The rows of each controller, in the order the study ran them.
struct ByController {
  std::vector<std::string> names;
  std::map<std::string, std::vector<const StudyRow*>> rows;
};

ByController GroupByController(const StudyResult& result) {
  ByController g;
  for (const StudyRow& row : result.rows) {
    if (!g.rows.count(row.controller)) g.names.push_back(row.controller);
    g.rows[row.controller].push_back(&row);
  }
  return g;
}

// A number for a table or a data file, or the placeholder for none.
std::string Num(const std::optional<double>& v, const char* missing,
                const char* format = "{:.6g}") {
  return v ? fmt::format(fmt::runtime(format), *v) : std::string(missing);
}

double FrequencyOf(const LimitCycle& c) { return 1.0 / c.period_s; }

// The predicted cycle to show: the attracting one with the largest amplitude, else the first.
const PredictedCycle* ShownCycle(const BacklashPrediction& p) {
  const PredictedCycle* best = nullptr;
  for (const PredictedCycle& c : p.cycles) {
    if (c.stable && (!best || c.output_amplitude_rad > best->output_amplitude_rad)) best = &c;
  }
  return best ? best : (p.cycles.empty() ? nullptr : &p.cycles.front());
}

// The quantity's name at the head of the report's sentence.
std::string QuantityName(StudyQuantity q) {
  switch (q) {
    case StudyQuantity::kPlay:
      return "Play";
    case StudyQuantity::kRunout:
      return "The runout";
    case StudyQuantity::kGrade:
      return "The accuracy grade";
    case StudyQuantity::kSetPoint:
      return "The set point";
    default:
      return "The tolerance";
  }
}

// The wheels' errors or the set point swept: the play at the set point, and its range.
bool AlongRevolution(StudyQuantity q) {
  return SweepsWheelErrors(q) || q == StudyQuantity::kSetPoint;
}

std::string AlongRevolutionText(const StudyOptions& o) {
  if (o.quantity == StudyQuantity::kSetPoint) {
    return "; each point moves the step's final value, where the load comes to rest, and the play "
           "column is the play computed from the teeth there (the wheels' runout makes it change "
           "along the revolution; docs/model.md, \"Manufacturing errors\")";
  }
  return fmt::format(
      "; the mesh has law teeth, with the scene's centre distance and thinnings{}. The play "
      "changes along the load's revolution: every point runs at the scene's set point, the play "
      "column is the play computed from the teeth there and the range its least and largest "
      "along the revolution; the exact map's worst cycle is its largest at every set point of "
      "the revolution (at the tightest and the loosest places and every {} deg)",
      o.quantity == StudyQuantity::kGrade
          ? "; each grade sets every swept wheel's runout F_rT and single pitch deviation limit "
            "f_pT from ISO 1328-1's formulas (docs/model.md, \"Manufacturing errors\")"
          : "",
      360 / kRevolutionPlaces);
}

std::string WorstText(const StudyRow& row) {
  if (!row.worst) return "-";
  if (row.worst->pp_deg == 0.0) return "rest everywhere";
  return fmt::format("{:.4g} deg pp at {:.4g} deg", row.worst->pp_deg, row.worst->set_point_deg);
}

std::string CycleText(const StudyRun& run) {
  if (run.status == "error" || run.status == "diverged" || run.status == "invalid") {
    return run.status;
  }
  if (!run.measured) return "-";
  const LimitCycle& c = run.measured->cycle;
  if (!c.found) return c.verdict;
  return fmt::format("{:.4g} deg @ {:.4g} Hz", c.first_harmonic, FrequencyOf(c));
}

// summary.csv: one row per controller and swept value; a tolerance sweep has the tolerance's
// column before the play it gave.
std::string SummaryCsv(const StudyOptions& o, const SweptKey& swept, const StudyResult& result) {
  const bool tolerance = swept.column != "play_deg";
  // The set point's own sweep has its column already, and no worst over the revolution.
  const bool along = AlongRevolution(o.quantity), errors = SweepsWheelErrors(o.quantity);
  std::string csv =
      "controller," + (tolerance ? swept.column + "," : std::string()) + "play_deg," +
      (errors  ? "set_point_deg,play_min_deg,play_max_deg,worst_map_pp_deg,worst_set_point_deg,"
       : along ? "play_min_deg,play_max_deg,"
               : "") +
      "status,reason,settling_time_s,overshoot_pct,steady_state_error_deg,"
      "iae,cycle,cycle_pp_deg,cycle_first_harmonic_deg,cycle_period_s,cycle_frequency_Hz,"
      "kick_deg_s,kicked_status,kicked_cycle,kicked_cycle_pp_deg,"
      "kicked_cycle_first_harmonic_deg,kicked_cycle_period_s,kicked_cycle_frequency_Hz," +
      std::string(kMapCsvHeader) +
      ",df_frequency_Hz,df_first_harmonic_deg,df_stable,df_frequency_error,"
      "df_first_harmonic_error,df_agrees\n";
  auto cycle_columns = [](const StudyRun& run) {
    if (!run.measured) return std::string(",,,,,");
    const LimitCycle& c = run.measured->cycle;
    if (!c.found) return fmt::format(",{},,,,", c.verdict);
    return fmt::format(",{},{:.6g},{:.6g},{:.6g},{:.6g}", c.verdict, c.peak_to_peak,
                       c.first_harmonic, c.period_s, FrequencyOf(c));
  };
  for (const StudyRow& row : result.rows) {
    const StudyRun& n = row.nominal;
    csv += row.controller + (tolerance ? fmt::format(",{}", row.value) : std::string());
    csv += fmt::format(",{}", row.play_deg);
    if (errors) {
      csv += fmt::format(",{},{},{},{},{}", row.set_point_deg, row.play_min_deg, row.play_max_deg,
                         row.worst ? fmt::format("{:.6g}", row.worst->pp_deg) : "",
                         row.worst ? fmt::format("{:.6g}", row.worst->set_point_deg) : "");
    } else if (along) {
      csv += fmt::format(",{},{}", row.play_min_deg, row.play_max_deg);
    }
    csv +=
        fmt::format(",{},{},{},{},{},{}", n.status, CsvField(n.reason), Num(n.settling_time_s, ""),
                    Num(n.overshoot_pct, ""), Num(n.steady_state_error_deg, ""), Num(n.iae, ""));
    csv += cycle_columns(n);
    csv += fmt::format(",{:.6g},{}", row.kick_deg_s, row.perturbed.status);
    csv += cycle_columns(row.perturbed);
    csv += MapCsvColumns(row);
    const DfComparison d = CompareWithPrediction(row);
    const PredictedCycle* p = ShownCycle(row.prediction);
    csv += d.predicted ? fmt::format(",{:.6g},{:.6g},{}", d.df_frequency_Hz,
                                     d.df_first_harmonic_deg, p->stable ? "yes" : "no")
                       : ",,,";
    csv += d.simulated && d.predicted
               ? fmt::format(",{:.4g},{:.4g}", d.frequency_error, d.first_harmonic_error)
               : ",,";
    csv += fmt::format(",{}\n", d.agrees ? "yes" : "no");
  }
  return csv;
}

// A tolerance sweep's second x axis: the computed play at (at most 8 of) the swept values, when
// every controller's scene gives the same play there; otherwise none (the tables have each play).
std::string PlayAxis(const SweptKey& swept, const ByController& g) {
  if (swept.column == "play_deg") return "";
  const std::vector<const StudyRow*>& first = g.rows.at(g.names.front());
  for (const std::string& name : g.names) {
    const std::vector<const StudyRow*>& rows = g.rows.at(name);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (std::abs(rows[i]->play_deg - first[i]->play_deg) > 1e-9) return "";
    }
  }
  std::string tics;
  const std::size_t stride = (first.size() + 7) / 8;
  for (std::size_t i = 0; i < first.size(); i += stride) {
    tics +=
        fmt::format("{}'{:.3f}' {}", tics.empty() ? "" : ", ", first[i]->play_deg, first[i]->value);
  }
  return fmt::format(
      "set link x2\nset x2tics ({})\nset xtics nomirror\n"
      "set x2label 'computed play at the driven wheel (deg)'\n",
      tics);
}

// The files of plots/: per controller a .dat with one line per swept value, step traces, and the
// .gp scripts that draw them (file name -> content; scripts are the entries ending in .gp).
// One controller's points, a line each: the metrics, the cycles and the DF's prediction.
std::string PlotData(const SweptKey& swept, const std::vector<const StudyRow*>& rows) {
  std::string dat = fmt::format(
      "# {} settling_s overshoot_pct sse_deg cycle_fh_deg kicked_fh_deg df_fh_deg cycle_Hz "
      "kicked_Hz df_Hz play_deg\n",
      swept.column);
  for (const StudyRow* row : rows) {
    const DfComparison d = CompareWithPrediction(*row);
    auto fh = [](const StudyRun& run) {
      return run.hunts() ? fmt::format("{:.6g}", run.measured->cycle.first_harmonic)
                         : std::string("0");
    };
    auto hz = [](const StudyRun& run) {
      return run.hunts() ? fmt::format("{:.6g}", FrequencyOf(run.measured->cycle))
                         : std::string("?");
    };
    const std::optional<double> sse = row->nominal.steady_state_error_deg;
    dat += fmt::format("{} {} {} {} {} {} {} {} {} {} {}\n", row->value,
                       Num(row->nominal.settling_time_s, "?"), Num(row->nominal.overshoot_pct, "?"),
                       sse ? fmt::format("{:.6g}", std::abs(*sse)) : std::string("?"),
                       fh(row->nominal), fh(row->perturbed),
                       d.predicted ? fmt::format("{:.6g}", d.df_first_harmonic_deg) : "0",
                       hz(row->nominal), hz(row->perturbed),
                       d.predicted ? fmt::format("{:.6g}", d.df_frequency_Hz) : "?", row->play_deg);
  }
  return dat;
}

// Step overlays: a handful of swept values per controller.
void AddStepOverlays(const SweptKey& swept, const ByController& g, const std::string& vs,
                     std::map<std::string, std::string>& files) {
  for (const std::string& name : g.names) {
    const auto& rows = g.rows.at(name);
    std::vector<std::size_t> picks;
    for (std::size_t k = 0; k < 5; ++k) {
      const std::size_t i = rows.size() == 1 ? 0 : k * (rows.size() - 1) / 4;
      if (picks.empty() || picks.back() != i) picks.push_back(i);
    }
    std::string plot;
    for (std::size_t i : picks) {
      const StudyRow& row = *rows[i];
      if (!row.nominal.measured) continue;
      std::string trace;
      for (const auto& [t, y] : row.nominal.measured->step_trace) {
        trace += fmt::format("{:.6g} {:.9g}\n", t, y);
      }
      const std::string file = fmt::format("step_{}_{}.dat", name, row.value);
      files[file] = trace;
      plot += fmt::format("{}'{}' using 1:2 with lines lw 1.5 title '{} {}'",
                          plot.empty() ? "plot " : ", \\\n     ", file, row.value, swept.unit);
    }
    if (plot.empty()) continue;
    files["step_" + name + ".gp"] = GnuplotScript(
        "step_" + name, fmt::format("Step response of {} for several values of {}", name, vs),
        "time after the step (s)", "load angle (deg)", plot, "");
  }
}

std::map<std::string, std::string> PlotFiles(const SweptKey& swept, const ByController& g) {
  std::map<std::string, std::string> files;
  std::string settling, overshoot, error, amplitude, frequency;
  int color = 1;
  for (const std::string& name : g.names) {
    files[name + ".dat"] = PlotData(swept, g.rows.at(name));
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
  const std::string& x = swept.label;
  const std::string axes = PlayAxis(swept, g);
  const std::string vs = swept.label.substr(0, swept.label.find(" ("));  // "play", ...
  files["settling_time.gp"] =
      GnuplotScript("settling_time", "Settling time vs " + vs, x, "t_s (s)", settling, axes);
  files["overshoot.gp"] =
      GnuplotScript("overshoot", "Overshoot vs " + vs, x, "overshoot (%)", overshoot, axes);
  files["steady_state_error.gp"] = GnuplotScript(
      "steady_state_error", "Steady-state error vs " + vs, x, "|e_ss| (deg)", error, axes);
  files["limit_cycle_first_harmonic.gp"] =
      GnuplotScript("limit_cycle_first_harmonic",
                    "Limit cycle: first harmonic of the load angle (0 = none), simulated and DF", x,
                    "first harmonic (deg)", amplitude, axes);
  files["limit_cycle_frequency.gp"] =
      GnuplotScript("limit_cycle_frequency", "Limit cycle frequency, simulated and DF", x,
                    "frequency (Hz)", frequency, axes, true);
  AddKickScanPlots(g.names, g.rows, files);
  AddStepOverlays(swept, g, vs, files);
  return files;
}

// The largest cycle's peak to peak against the swept value, per controller: the exact map's
// prediction and the Bullet runs (as run, and kicked), with the --max-cycle-deg bound and each
// controller's answer; only for a study that asks the tolerance question.
void AddCyclePpPlot(const StudyOptions& o, const SweptKey& swept, const ByController& g,
                    const std::vector<ToleranceAnswer>& answers,
                    std::map<std::string, std::string>& files) {
  if (answers.empty()) return;
  std::string plot, marks;
  int color = 1;
  for (const std::string& name : g.names) {
    const bool worst = SweepsWheelErrors(o.quantity);
    std::string dat = fmt::format("# {} predicted_pp_deg run_pp_deg kicked_pp_deg{}\n",
                                  swept.column, worst ? " worst_over_revolution_pp_deg" : "");
    for (const StudyRow* row : g.rows.at(name)) {
      auto pp = [](const StudyRun& run) {
        return run.hunts() ? fmt::format("{:.6g}", run.measured->cycle.peak_to_peak)
                           : std::string("0");
      };
      const HuntingCycle* largest = row->hunting.largest_attracting();
      dat += fmt::format("{} {} {} {}\n", row->value,
                         !row->hunting.available ? std::string("?")
                         : largest               ? fmt::format("{:.6g}", RadToDeg(largest->pp_rad))
                                                 : std::string("0"),
                         pp(row->nominal), pp(row->perturbed));
      if (worst) {
        dat.back() = ' ';
        dat += row->worst ? fmt::format("{:.6g}\n", row->worst->pp_deg) : std::string("?\n");
      }
    }
    files["cycle_pp_" + name + ".dat"] = dat;
    plot += fmt::format(
        "{0}'cycle_pp_{1}.dat' using 1:2 with linespoints pt 7 lc {2} title '{1} (exact map)', "
        "\\\n     'cycle_pp_{1}.dat' using 1:4 with points pt 6 ps 1.3 lc {2} title '{1} "
        "(Bullet, kicked)', \\\n     'cycle_pp_{1}.dat' using 1:3 with points pt 1 lc {2} "
        "title '{1} (Bullet, as run)'",
        plot.empty() ? "plot " : ", \\\n     ", name, color);
    if (worst) {
      plot += fmt::format(
          ", \\\n     'cycle_pp_{0}.dat' using 1:5 with linespoints pt 5 dt 2 lc {1} title '{0} "
          "(exact map, worst set point)'",
          name, color);
    }
    for (const ToleranceAnswer& a : answers) {
      if (a.controller != name || !a.largest_value) continue;
      // The bisection's bracket (the map's cycle at both ends) and the Bullet run at the answer.
      // Above every swept value there is no bracket's upper end to draw.
      files["cycle_pp_answer_" + name + ".dat"] =
          fmt::format("# {} map_pp_deg bullet_pp_deg\n{} {:.6g} {:.6g}\n", swept.column,
                      *a.largest_value, a.predicted_pp_deg, a.confirmed_pp_deg) +
          (a.above_all ? std::string()
                       : fmt::format("{} {:.6g} ?\n", a.first_over_value, a.first_over_pp_deg));
      plot += fmt::format(
          ", \\\n     'cycle_pp_answer_{0}.dat' using 1:2 with points pt 3 ps 1.6 lc {1} title "
          "'{0}: the bracket (exact map)', \\\n     'cycle_pp_answer_{0}.dat' using 1:3 with "
          "points pt 8 ps 1.6 lc {1} title '{0}: Bullet at the answer'",
          name, color);
      marks += fmt::format(
          "set arrow from {0:.9g}, graph 0 to {0:.9g}, graph 1 nohead dt 2 lc {1}\n"
          "set label '{2}: up to {0:.4g}' at {0:.9g}, graph {3:.2f} offset 0.5,0\n",
          *a.largest_value, color, name, 0.95 - 0.07 * (color - 1));
    }
    ++color;
  }
  plot += fmt::format(", \\\n     {:.9g} with lines dt 3 lw 2 lc rgb 'red' title 'bound {} deg'",
                      *o.max_cycle_deg, *o.max_cycle_deg);
  files["cycle_pp.gp"] = GnuplotScript(
      "cycle_pp", "Largest hunting cycle against the swept value, with the bound and the answers",
      swept.label, "peak to peak (deg)", plot, PlayAxis(swept, g) + marks);
}

// Writes the plot files and draws them; says what went wrong, if anything, on stderr too.
std::string WriteAndDrawPlots(const fs::path& plots,
                              const std::map<std::string, std::string>& files) {
  const std::string problem = DrawWithGnuplot(plots, files);
  if (!problem.empty()) {
    std::cerr << "warning: " << problem << "; the scripts and data are in " << plots << "\n";
  }
  return problem;
}

std::string PredictionText(const StudyRow& row, const DfComparison& d) {
  if (d.predicted) {
    return fmt::format("{:.4g} deg @ {:.4g} Hz", d.df_first_harmonic_deg, d.df_frequency_Hz);
  }
  if (!row.prediction.available) return "n/a: " + row.prediction.note;
  return "no intersection";
}

// One controller's table and the verdict on its describing function, from its rows alone.
// A tolerance sweep has the tolerance's column before the play it gave.
std::string ControllerSection(const StudyOptions& o, const SweptKey& swept, const std::string& name,
                              const std::vector<const StudyRow*>& rows) {
  const bool tolerance = swept.column != "play_deg";
  const bool errors = SweepsWheelErrors(o.quantity);
  std::string md = fmt::format("## {}\n\n`{}`\n\n", name, rows.front()->scene);
  std::vector<std::string> header = {"play (deg)",
                                     "t_s (s)",
                                     "overshoot (%)",
                                     "e_ss (deg)",
                                     "cycle as run (first harmonic @ f)",
                                     "cycle after the kick",
                                     "DF prediction",
                                     "DF error (f, first harmonic)"};
  if (errors) {
    header.insert(header.begin() + 1, "play along the revolution (deg)");
    header.insert(header.begin() + 2, "exact map's worst cycle (at set point)");
  }
  if (tolerance) header.insert(header.begin(), swept.label);
  MarkdownTable table(header);
  int agree = 0, total = 0;
  double ratio_lo = 1e300, ratio_hi = 0.0, error_lo = 1e300, error_hi = -1e300;
  for (const StudyRow* row : rows) {
    const DfComparison d = CompareWithPrediction(*row);
    const std::string errors_text =
        d.simulated && d.predicted ? fmt::format("{:+.0f} %, {:+.0f} %", 100 * d.frequency_error,
                                                 100 * d.first_harmonic_error)
                                   : (d.agrees ? "both none" : "one side none");
    std::vector<std::string> cells = {
        tolerance ? fmt::format("{:.4f}", row->play_deg) : fmt::format("{}", row->play_deg),
        Num(row->nominal.settling_time_s, "never", "{:.4f}"),
        Num(row->nominal.overshoot_pct, "-", "{:.3f}"),
        Num(row->nominal.steady_state_error_deg, "-", "{:.3g}"),
        CycleText(row->nominal),
        CycleText(row->perturbed),
        PredictionText(*row, d),
        errors_text};
    if (errors) {
      cells.insert(cells.begin() + 1,
                   fmt::format("{:.4f} to {:.4f}", row->play_min_deg, row->play_max_deg));
      cells.insert(cells.begin() + 2, WorstText(*row));
    }
    if (tolerance) cells.insert(cells.begin(), fmt::format("{}", row->value));
    table.Row(std::move(cells));
    if (row->play_deg > 0.0) {
      ++total;
      agree += d.agrees;
    }
    if (d.simulated && d.predicted) {
      ratio_lo = std::min(ratio_lo, d.df_frequency_Hz / d.sim_frequency_Hz);
      ratio_hi = std::max(ratio_hi, d.df_frequency_Hz / d.sim_frequency_Hz);
      error_lo = std::min(error_lo, 100 * d.first_harmonic_error);
      error_hi = std::max(error_hi, 100 * d.first_harmonic_error);
    }
  }
  md += table.Text();
  if (ratio_hi > 0.0) {
    md += fmt::format(
        "\nWhere both have a cycle: predicted / simulated frequency {:.3g} to {:.3g}, first "
        "harmonic error {:+.1f} % to {:+.1f} %.",
        ratio_lo, ratio_hi, error_lo, error_hi);
  }
  const double pct = 100 * kRelativeAgreement;
  md += fmt::format(
      "\nDescribing function against the simulation ({} values with play): {}.\n\n", total,
      agree == total ? fmt::format("they agree (within {:.0f} %) at all of them", pct)
      : agree == 0   ? fmt::format("**they disagree at every one** (more than {:.0f} % off in "
                                     "frequency or first harmonic, or only one side has a cycle)",
                                   pct)
                     : fmt::format("**they disagree at {} of them**", total - agree));
  return md;
}

// Why the prediction missed, said only as far as this study's own rows show it: which quantity
// is off, and what the contact law of the rows that disagree is.
std::string DisagreementExplanation(const StudyResult& result) {
  int both = 0, first_harmonic_close = 0, frequency_off = 0;
  bool dead_zone = false, teeth = false, elastic = false;
  std::vector<double> restitutions;
  for (const StudyRow& row : result.rows) {
    const DfComparison d = CompareWithPrediction(row);
    if (row.play_deg <= 0.0 || d.agrees) continue;
    const models::ContactLaw law = row.mesh.law;
    (law == models::ContactLaw::kDeadZone ? dead_zone
     : law == models::ContactLaw::kTeeth  ? teeth
                                          : elastic) = true;
    if (law != models::ContactLaw::kElastic &&
        std::find(restitutions.begin(), restitutions.end(), row.mesh.restitution) ==
            restitutions.end()) {
      restitutions.push_back(row.mesh.restitution);
    }
    if (!d.simulated || !d.predicted) continue;
    ++both;
    first_harmonic_close += std::abs(d.first_harmonic_error) <= kRelativeAgreement;
    frequency_off += std::abs(d.frequency_error) > kRelativeAgreement;
  }
  // Tooth contact is rigid too: stiff, impulsive, the restitution its only loss.
  const bool rigid = dead_zone || teeth;
  if (!rigid && !elastic) return "";
  std::string md = "Where they disagree: ";
  if (both > 0 && first_harmonic_close == both && frequency_off == both) {
    md += fmt::format(
        "at all {} values where both have a cycle the first harmonic is within {:.0f} % and the "
        "frequency is not. ",
        both, 100 * kRelativeAgreement);
  } else if (both > 0) {
    md += fmt::format(
        "of the {} values where both have a cycle, {} have the first harmonic within {:.0f} % and "
        "{} "
        "the frequency more than {:.0f} % off. ",
        both, first_harmonic_close, 100 * kRelativeAgreement, frequency_off,
        100 * kRelativeAgreement);
  }
  if (rigid) {
    std::string es;
    for (double e : restitutions) es += fmt::format("{}{}", es.empty() ? "" : ", ", e);
    md += fmt::format(
        "These meshes are rigid ({}, restitution e = {}). The describing function assumes "
        "the gap swings sinusoidally and just touches the flanks (A -> b/2 for rigid contact), and "
        "its rigid limit is the same for any restitution",
        dead_zone && teeth ? "dead zone and tooth contact"
        : teeth            ? "tooth contact"
                           : "dead zone",
        es);
    const bool plastic = restitutions.size() == 1 && restitutions.front() == 0.0;
    md += plastic ? "; with e = 0 the impacts are plastic: the load crosses the gap and stops "
                    "dead at each flank, a wave far from a sine, whose timing the dropped "
                    "harmonics carry. Towards e = 1, or with a soft elastic contact, the "
                    "hypothesis holds better.\n\n"
                  : ".\n\n";
  } else {
    md +=
        "These meshes are elastic; the describing function of a spring-damper outside the gap "
        "holds when the contact is soft enough for the motion to stay near a sine.\n\n";
  }
  return md;
}

std::string ReportMarkdown(const StudyOptions& o, const StudyResult& result, double kick_time_s,
                           const ByController& g, const std::string& plot_problem) {
  std::string md = "# Backlash study\n\n";
  if (!o.command_line.empty()) md += fmt::format("Made by `{}`.\n\n", o.command_line);
  md += ToleranceSection(o, result, plot_problem.empty());
  const SweptKey swept = SweptKeyOf(o);
  md += fmt::format("{} swept in {} from {} to {} ({} values) for {} controller{}",
                    QuantityName(o.quantity), swept.keys_text("`"), o.values.front(),
                    swept.With(o.values.back()), o.values.size(), g.names.size(),
                    g.names.size() == 1 ? "" : "s");
  if (SweepsWheelErrors(o.quantity) || o.quantity == StudyQuantity::kSetPoint) {
    md += AlongRevolutionText(o);
  } else if (o.quantity != StudyQuantity::kPlay) {
    md += fmt::format(
        "; the mesh has law teeth, and its play at the driven wheel is computed from the teeth at "
        "every point (the play column and the plots' upper axis){}",
        o.quantity == StudyQuantity::kCentreDistanceError
            ? ", with the thinnings as the scene gives them"
            : ", with the scene's centre distance and the other wheels' thinnings");
  }
  md += fmt::format(
      ". Every point runs twice: as the scene is, and with a load kick at t = {} s "
      "(an angular impulse on the load side, {} to {} deg/s with a random sign, seed {}), because "
      "a hunting cycle can coexist with a rest state. Limit cycles are looked for in the last {} s "
      "of each run (half the peak-to-peak at least {:g} deg, regular periods, not decaying); the "
      "tables give each cycle's first harmonic (of the load angle), summary.csv also its peak to "
      "peak.\n\n",
      kick_time_s, 0.5 * o.kick_deg_s, o.kick_deg_s, o.seed, o.window_s, kRestAmplitude_deg);
  if (!result.rows.empty()) {
    md += fmt::format("Describing function: {}.\n\n", result.rows.back().prediction.note);
  }
  if (plot_problem.empty()) {
    md +=
        "![settling time](plots/settling_time.png)\n![overshoot](plots/overshoot.png)\n"
        "![steady-state error](plots/steady_state_error.png)\n"
        "![limit cycle first harmonic](plots/limit_cycle_first_harmonic.png)\n"
        "![limit cycle frequency](plots/limit_cycle_frequency.png)\n"
        "![kick scan](plots/kick_scan.png)\n";
    for (const std::string& name : g.names) {
      md += fmt::format("![step responses of {0}](plots/step_{0}.png)\n", name);
    }
    md += "\n";
  } else {
    md += fmt::format("Plots not drawn: {}. The gnuplot scripts and data are in plots/.\n\n",
                      plot_problem);
  }
  for (const std::string& name : g.names) {
    md += ControllerSection(o, swept, name, g.rows.at(name));
    md += MapSection(name, g.rows.at(name));
  }
  md += CycleMapSection(o, result, plot_problem.empty());
  md += DisagreementExplanation(result);
  md += fmt::format("Worst case: {}.{}\n", result.worst_case,
                    result.worst_video ? " Video: [worst.mp4](worst.mp4)." : "");
  return md;
}

}  // namespace

DfComparison CompareWithPrediction(const StudyRow& row) {
  DfComparison c;
  const StudyRun& run = row.judged();
  if (run.hunts()) {
    c.simulated = true;
    c.sim_frequency_Hz = FrequencyOf(run.measured->cycle);
    c.sim_first_harmonic_deg = run.measured->cycle.first_harmonic;
  }
  if (const PredictedCycle* p = ShownCycle(row.prediction)) {
    c.predicted = true;
    c.df_frequency_Hz = p->frequency_Hz;
    c.df_first_harmonic_deg = RadToDeg(p->output_amplitude_rad);
  }
  if (c.simulated && c.predicted) {
    c.frequency_error = (c.df_frequency_Hz - c.sim_frequency_Hz) / c.sim_frequency_Hz;
    c.first_harmonic_error =
        (c.df_first_harmonic_deg - c.sim_first_harmonic_deg) / c.sim_first_harmonic_deg;
    c.agrees = std::abs(c.frequency_error) <= kRelativeAgreement &&
               std::abs(c.first_harmonic_error) <= kRelativeAgreement;
  } else {
    c.agrees = c.simulated == c.predicted;
  }
  return c;
}

void WriteStudyReport(const StudyOptions& o, const StudyResult& result, double kick_time_s) {
  const ByController g = GroupByController(result);
  const SweptKey swept = SweptKeyOf(o);
  WriteFileAtomically(o.out / "summary.csv", SummaryCsv(o, swept, result));
  std::map<std::string, std::string> plots = PlotFiles(swept, g);
  AddCycleMapPlots(o, result.maps, plots);
  AddCyclePpPlot(o, swept, g, result.tolerances, plots);
  if (!result.tolerances.empty()) {
    WriteFileAtomically(o.out / "tolerance.csv", ToleranceCsv(o, result.tolerances));
  }
  const std::string plot_problem = WriteAndDrawPlots(o.out / "plots", plots);
  const std::string markdown = ReportMarkdown(o, result, kick_time_s, g, plot_problem);
  WriteFileAtomically(o.out / "report.md", markdown);
  WriteHtmlReport(o.out, markdown, "gearsim backlash study");
}

}  // namespace gearsim::sim
