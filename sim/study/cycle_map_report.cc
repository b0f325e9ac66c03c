#include "sim/study/cycle_map_report.h"

#include <fmt/format.h>

#include <algorithm>

#include "sim/core/text.h"
#include "sim/report/markdown.h"
#include "sim/study/study_report.h"

namespace gearsim::sim {
namespace {

std::string MapName(const CycleMap& map) {
  return fmt::format("map_{}_{}", map.axis == MapAxis::kGainScale ? "gain" : "restitution",
                     map.controller);
}

std::string AxisLabel(MapAxis axis) {
  return axis == MapAxis::kGainScale ? "controller gain scale" : "restitution e";
}

// The largest peak to peak of a map, 0 without a cycle.
double LargestPp(const CycleMap& map) {
  double largest = 0.0;
  for (const auto& line : map.pp_deg)
    for (const std::optional<double>& pp : line) largest = std::max(largest, pp.value_or(0.0));
  return largest;
}

// Per row of the map (gain scale or restitution), the swept values where a cycle exists.
std::string MapSummary(const StudyOptions& o, const CycleMap& map) {
  const SweptKey swept = SweptKeyOf(o);
  MarkdownTable table(
      {AxisLabel(map.axis), swept.label + " with a cycle", "largest peak to peak (deg)"});
  for (std::size_t iy = 0; iy < map.y.size(); ++iy) {
    std::string with;
    double largest = 0.0;
    int mapped = 0, hunting = 0;
    for (std::size_t ix = 0; ix < map.x.size(); ++ix) {
      const std::optional<double>& pp = map.pp_deg[iy][ix];
      mapped += pp.has_value();
      if (pp && *pp > 0.0) {
        ++hunting;
        with += fmt::format("{}{}", with.empty() ? "" : ", ", map.x[ix]);
        largest = std::max(largest, *pp);
      }
    }
    // All of them in a few words: the common case of a cycle at every value with play.
    if (hunting == mapped && hunting > 1) {
      with = fmt::format("all {} with a map", hunting);
    } else if (hunting == 0) {
      with = "none (rest)";
    }
    table.Row({fmt::format("{}", map.y[iy]), with,
               hunting == 0 ? std::string("0") : fmt::format("{:.4g}", largest)});
  }
  return table.Text();
}

}  // namespace

// The answer to the digits the bisection supports: rounded down (it is an "up to") to the
// bracket's first significant decimal.
std::string Supported(double value, double bracket) {
  if (!(bracket > 0.0)) return fmt::format("{:.6g}", value);
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(bracket))));
  const double scale = std::pow(10.0, decimals);
  return fmt::format("{:.{}f}", std::floor(value * scale) / scale, decimals);
}

std::string ToleranceText(const StudyOptions& o, const ToleranceAnswer& a) {
  const SweptKey swept = SweptKeyOf(o);
  const std::string quantity = swept.label.substr(0, swept.label.find(" ("));
  if (!a.largest_value) {
    return fmt::format(
        "{}: the cycle is at least {} deg peak to peak already at the first swept value",
        a.controller, a.bound_deg);
  }
  const bool everywhere = SweepsWheelErrors(o.quantity);
  std::string text = fmt::format(
      "{}: {} up to {}{} keeps the predicted cycle below {} deg peak to peak{} ({:.6g} deg "
      "there",
      a.controller, quantity,
      Supported(*a.largest_value, a.bracket) + (swept.unit.empty() ? "" : " " + swept.unit),
      swept.column == "play_deg" ? std::string()
      : everywhere ? fmt::format(" (play {:.4f} deg at the worst set point, {:.4g} deg)",
                                 a.play_deg, a.set_point_deg)
                   : fmt::format(" (play {:.4f} deg)", a.play_deg),
      a.bound_deg, everywhere ? " at every set point of the revolution" : "", a.predicted_pp_deg);
  text += a.above_all ? fmt::format(
                            "; no swept value reaches it, so the answer is at least the "
                            "range's end)")
          : o.quantity == StudyQuantity::kGrade
              ? fmt::format("; {:.6g} deg at grade {})", a.first_over_pp_deg, a.first_over_value)
              : fmt::format("; {:.6g} deg at {:.6g} {}; {} bisections to a bracket of {:.2g} {})",
                            a.first_over_pp_deg, a.first_over_value, swept.unit, a.bisections,
                            a.bracket, swept.unit);
  if (a.confirm_status != "ok") return text + "; the confirming run failed: " + a.confirm_status;
  const std::string run =
      a.confirmed_pp_deg > 0.0
          ? fmt::format(
                "{:.6g} deg peak to peak, {:+.2f} % from the prediction", a.confirmed_pp_deg,
                a.predicted_pp_deg > 0.0 ? 100.0 * (a.confirmed_pp_deg / a.predicted_pp_deg - 1.0)
                                         : 0.0)
          : std::string("at rest");
  text += fmt::format(
      "; the Bullet run there, kicked {:.4g} deg/s: {}: prediction {} (within {:.0f} %), run {} "
      "the bound",
      a.confirm_kick_deg_s, run, a.prediction_confirmed ? "confirmed" : "**not confirmed**",
      100.0 * kToleranceAgreement, a.run_below_bound ? "below" : "**above**");
  if (!SweepsWheelErrors(o.quantity)) return text;
  return text + fmt::format(
                    "; the play probe finds {:.4f} deg there (Bullet's wheels as made), where "
                    "the map's cycle is {:.6g} deg{}",
                    a.probed_play_deg, a.probed_map_pp_deg,
                    a.probed_map_pp_deg > 0.0 && a.confirmed_pp_deg > 0.0
                        ? fmt::format(" ({:+.2f} % from the run)",
                                      100.0 * (a.confirmed_pp_deg / a.probed_map_pp_deg - 1.0))
                        : std::string());
}

std::string ToleranceCsv(const StudyOptions& o, const std::vector<ToleranceAnswer>& answers) {
  const SweptKey swept = SweptKeyOf(o);
  std::string csv = fmt::format(
      "controller,max_cycle_pp_deg,largest_{0},bracket_{0},{1}predicted_pp_deg,above_all_swept,"
      "first_over_{0},first_over_pp_deg,bisections,confirm_kick_deg_s,confirm_status,"
      "confirmed_pp_deg,prediction_confirmed,run_below_bound{2}\n",
      swept.column,
      swept.column == "play_deg"      ? ""
      : SweepsWheelErrors(o.quantity) ? "play_deg,set_point_deg,"
                                      : "play_deg,",
      SweepsWheelErrors(o.quantity) ? ",probed_play_deg,probed_map_pp_deg" : "");
  for (const ToleranceAnswer& a : answers) {
    csv += fmt::format("{},{},{},{},", a.controller, a.bound_deg,
                       a.largest_value ? fmt::format("{:.9g}", *a.largest_value) : "",
                       a.above_all || !a.largest_value ? "" : fmt::format("{:.3g}", a.bracket));
    if (swept.column != "play_deg") csv += fmt::format("{:.9g},", a.play_deg);
    if (SweepsWheelErrors(o.quantity)) csv += fmt::format("{:.9g},", a.set_point_deg);
    const std::string status = CsvField(a.confirm_status);
    csv += fmt::format("{:.6g},{},{},{},{},{:.6g},{},{:.6g},{},{}\n", a.predicted_pp_deg,
                       a.above_all ? "true" : "false",
                       a.above_all ? std::string() : fmt::format("{:.9g}", a.first_over_value),
                       a.above_all ? std::string() : fmt::format("{:.6g}", a.first_over_pp_deg),
                       a.bisections, a.confirm_kick_deg_s, status, a.confirmed_pp_deg,
                       a.prediction_confirmed ? "true" : "false",
                       a.run_below_bound ? "true" : "false");
    if (SweepsWheelErrors(o.quantity)) {
      csv.back() = ',';
      csv += fmt::format("{:.9g},{:.6g}\n", a.probed_play_deg, a.probed_map_pp_deg);
    }
  }
  return csv;
}

void AddCycleMapPlots(const StudyOptions& o, const std::vector<CycleMap>& maps,
                      std::map<std::string, std::string>& files) {
  const SweptKey swept = SweptKeyOf(o);
  for (const CycleMap& map : maps) {
    const std::string name = MapName(map);
    // One scan line per row of the map, as gnuplot's `with image` reads a grid; ? is no map.
    std::string dat =
        fmt::format("# {} {} cycle_pp_deg (0: at rest, ?: no exact map)\n", swept.column,
                    map.axis == MapAxis::kGainScale ? "gain_scale" : "restitution");
    for (std::size_t iy = 0; iy < map.y.size(); ++iy) {
      for (std::size_t ix = 0; ix < map.x.size(); ++ix) {
        const std::optional<double>& pp = map.pp_deg[iy][ix];
        dat += fmt::format("{} {} {}\n", map.x[ix], map.y[iy],
                           pp ? fmt::format("{:.6g}", *pp) : std::string("?"));
      }
      dat += "\n";
    }
    files[name + ".dat"] = dat;
    files[name + ".gp"] = GnuplotScript(
        name,
        fmt::format("{}: largest hunting cycle (exact map), peak to peak (deg), 0 at rest",
                    map.controller),
        swept.label, AxisLabel(map.axis),
        fmt::format("plot '{}.dat' using 1:2:3 with image title ''", name),
        fmt::format("set cblabel 'peak to peak (deg)'\nset palette defined (0 '#ffffff', 1 "
                    "'#fdd49e', 2 '#fc8d59', 3 '#d7301f', 4 '#7f0000')\nset cbrange [0:{:.6g}]\n"
                    "set autoscale fix\nunset grid\n",
                    std::max(LargestPp(map), 1e-9)));
  }
}

std::string ToleranceSection(const StudyOptions& o, const StudyResult& result, bool plots_drawn) {
  if (result.tolerances.empty()) return "";
  std::string md = fmt::format(
      "## The tolerance answer\n\nThe largest swept value for which the predicted cycle stays "
      "below {} deg peak to peak at every swept value up to it: the first swept value whose "
      "largest cycle (over the kick scan{}) reaches the bound, then bisection on the prediction "
      "between it and the value before it{}; one Bullet run at the answer confirms it "
      "(tolerance.csv{}).\n\n",
      *o.max_cycle_deg,
      SweepsWheelErrors(o.quantity) ? ", and over the set points of the revolution" : "",
      o.quantity == StudyQuantity::kGrade ? " (none for a grade: the classes are whole)" : "",
      SweepsWheelErrors(o.quantity) ? "; it rests at the worst set point" : "");
  for (const ToleranceAnswer& a : result.tolerances) md += "- " + ToleranceText(o, a) + ".\n";
  md += "\n";
  if (plots_drawn) md += "![cycle size against the swept value](plots/cycle_pp.png)\n\n";
  return md;
}

std::string CycleMapSection(const StudyOptions& o, const StudyResult& result, bool plots_drawn) {
  if (result.maps.empty()) return "";
  std::string md = "## Exact map over more points\n\n";
  if (!result.maps.empty()) {
    md +=
        "The largest hunting cycle the exact one-period map finds from +-0.1, 1, 10, 100, 1000 "
        "deg/s load kicks at rest, peak to peak of the load angle (0: every kick ends at rest). "
        "The gain scale multiplies every controller gain (PID kp, ki, kd; state feedback K, Nbar, "
        "K_I), the restitution is that of the swept mesh; each cell is the point as the study ran "
        "it with that change. No Bullet run: these are predictions.\n\n";
  }
  for (const CycleMap& map : result.maps) {
    md += fmt::format("### {} against {}\n\n", map.controller, AxisLabel(map.axis));
    if (plots_drawn) md += fmt::format("![{0}](plots/{0}.png)\n\n", MapName(map));
    md += fmt::format("{} cells with a cycle, {} at rest{}.\n\n", map.cycles, map.rests,
                      map.unavailable > 0
                          ? fmt::format(", {} without an exact map (no play, or a scene the map "
                                        "does not cover)",
                                        map.unavailable)
                          : std::string());
    md += MapSummary(o, map) + "\n";
  }
  return md;
}

}  // namespace gearsim::sim
