#include "sim/design/tune_report.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "sim/core/files.h"
#include "sim/core/text.h"
#include "sim/report/gnuplot.h"

namespace gearsim::sim {
namespace {

std::string Value(double v) {
  if (!std::isfinite(v)) return v > 0 ? "never" : "-";
  return fmt::format("{:.4g}", v);
}

std::string Unit(const std::string& name) {
  if (name.ends_with("_s")) return "s";
  if (name == "overshoot_pct") return "%";
  if (name == "disturbance_attenuation") return "per V";
  return "";
}

// `unjudged` says what became of a target without a limit (the energy).
std::string TargetLine(const TuneTarget& start, const TuneTarget& tuned,
                       const std::string& unjudged) {
  if (!tuned.judged) {
    return fmt::format("  {:<24} {:>10}  {:>10}  ({})\n", start.name, Value(start.value),
                       Value(tuned.value), unjudged);
  }
  const std::string where =
      tuned.at_Hz ? fmt::format("  (at {:.4g} Hz)", *tuned.at_Hz) : std::string();
  return fmt::format("  {:<24} {:>10}  {:>10}  {} {:<14} {}{}\n", start.name, Value(start.value),
                     Value(tuned.value),
                     tuned.lower_limit ? ">=" : "<=", Value(tuned.limit) + " " + Unit(tuned.name),
                     tuned.met() ? "met" : "MISSED", where);
}

}  // namespace

std::string TuneReport(const ScenarioConfig& base, const TuneRequest& request,
                       const TuneOutcome& o) {
  std::string t = fmt::format("tune       {} on {}\n", o.structure.description(), base.source_file);
  t += fmt::format(
      "loop       as it runs: the scene's controller code at Ts = {} s against the plant's ZOH "
      "model, the command clamped to its range; distance from -1 held >= {}\n",
      base.time.control_period_s, request.min_distance);
  t += fmt::format(
      "search     Halton scan of {} points (seed {}), {} COBYLA searches of <= {} "
      "evaluations; {} evaluations in all\n",
      request.scan_points, request.seed, request.searches, request.evaluations_per_search,
      o.evaluations);
  t += request.least_energy ? fmt::format(
                                  "objective  the least control energy once every spec holds with "
                                  "headroom {} (value <= limit / {})\n",
                                  request.headroom, request.headroom)
                            : "objective  the largest common headroom on every spec\n";
  for (const std::string& n : o.not_tuned) t += fmt::format("not tuned  {}\n", n);
  for (const TriedStructure& s : o.ladder) {
    std::string missed;
    for (const std::string& m : s.missed) missed += (missed.empty() ? "" : ", ") + m;
    t += fmt::format("structure  {:<22} {}\n", s.text.empty() ? "(the scene's)" : s.text,
                     s.met ? "every spec met" : "misses " + missed);
  }
  if (!o.ladder.empty()) {
    const TriedStructure& chosen = o.ladder.back();
    t += fmt::format("structure  {}: {}\n",
                     chosen.met ? "chose the simplest that meets every spec"
                                : "none meets every spec; the richest",
                     chosen.description);
  }
  t += "parameters (start -> tuned)\n";
  const auto& params = o.structure.parameters();
  for (std::size_t i = 0; i < params.size(); ++i) {
    t += fmt::format("  {:<24} {:>12.6g} -> {:<12.6g} {}{}\n", params[i].name, o.start.values[i],
                     o.best.values[i], params[i].meaning,
                     params[i].added ? " (added by --structure)" : "");
  }
  t += fmt::format("targets    {:<24} {:>10}  {:>10}  limit\n", "", "scene's", "tuned");
  const auto& a = o.scene.targets;
  const auto& b = o.best.evaluation.targets;
  const std::string unjudged =
      request.least_energy ? "minimized once the specs hold" : "reported, not minimized";
  for (std::size_t i = 0; i < a.size(); ++i) t += TargetLine(a[i], b[i], unjudged);
  if (!o.best.evaluation.stable) t += "           the best loop found is unstable\n";
  if (o.best.met) {
    t += "result     every spec met on the loop as it runs\n";
    return t;
  }
  t += "result     no controller of this structure found meets every spec\n";
  std::string missed;
  for (const TuneTarget& target : o.best.evaluation.targets) {
    if (!target.met()) missed += (missed.empty() ? "" : ", ") + target.name;
  }
  t += fmt::format("tuned      the controller above misses {}{}\n", missed,
                   o.binding.empty() ? ""
                                     : " (of the controllers that meet every spec but one, the "
                                       "one whose missed spec comes closest to its limit)");
  for (const BindingSpec& s : o.binding) {
    t += fmt::format(
        "binding    {}: without it the others are met; with them held it reaches {} against "
        "{}\n",
        s.name, s.best ? Value(*s.best) : std::string("nothing (the others could not be held)"),
        Value(s.limit));
  }
  for (const auto& pair : o.binding_pairs) {
    t += fmt::format("binding    {} and {} together: without both the others are met\n", pair[0],
                     pair[1]);
  }
  if (base.controller.kind == ControllerConfig::Kind::kCascade && request.structure.empty()) {
    t +=
        "hint       a structure with more roll-off may do better, e.g. --structure cascade:1/3,2/2 "
        "(two more poles on C1)\n";
  }
  if (o.binding.empty() && o.binding_pairs.empty() && request.explain) {
    t += "binding    no single spec or pair: dropping any one or two leaves the rest unmet (or "
         "the distance from -1 cannot be held)\n";
  }
  return t;
}

std::string TunedScene(const ScenarioConfig& base, const TuneOutcome& o,
                       const std::string& report) {
  YAML::Node root = YAML::Clone(*base.resolved_tree);
  root["name"] = base.name + "_tuned";
  root["controller"] = o.structure.SceneNode(o.best.values);
  YAML::Emitter out;
  out << root;
  return "# Written by `gearsim design tune`.\n" + Commented(report) + out.c_str() + "\n";
}

std::string WriteTradeOff(const std::filesystem::path& folder, const TuneOutcome& o) {
  std::string csv =
      "relaxed_spec,relaxed_limit,binding_spec,binding_value,binding_limit,others_held";
  for (const TunedParameter& p : o.structure.parameters()) csv += "," + p.name;
  csv += "\n";
  std::vector<std::string> relaxed;
  for (const FrontPoint& f : o.front) {
    csv += fmt::format("{},{},{},{},{},{}", f.relaxed, f.relaxed_limit, f.binding, f.binding_value,
                       f.binding_limit, f.others_held ? 1 : 0);
    for (double v : f.values) csv += fmt::format(",{}", v);
    csv += "\n";
    const std::string key = f.binding + " vs " + f.relaxed;
    if (std::find(relaxed.begin(), relaxed.end(), key) == relaxed.end()) relaxed.push_back(key);
  }
  // One panel per (binding, relaxed) pair, its rows picked by gnuplot's column tests.
  std::string panels =
      fmt::format("set multiplot layout {},1\nset grid\nset key top right\n", relaxed.size());
  for (const std::string& key : relaxed) {
    const std::size_t cut = key.find(" vs ");
    const std::string binding = key.substr(0, cut), spec = key.substr(cut + 4);
    const auto first = std::find_if(o.front.begin(), o.front.end(), [&](const FrontPoint& f) {
      return f.binding == binding && f.relaxed == spec;
    });
    const bool log_y = binding.find("attenuation") != std::string::npos;
    panels += fmt::format(
        "{}set title {}\nset xlabel {}\nset ylabel {}\nset format x '%.3g'\n"
        "set offsets graph 0.02, graph 0.02, graph 0.1, graph 0.1\n"
        "plot 'trade_off.csv' using ((strcol(1) eq {} && strcol(3) eq {} && $6 == 1) ? $2 : 1/0):4 "
        "with linespoints lw 2 pt 7 lc rgb '#6a3d9a' title 'best with the others held', "
        "{} with lines dt 2 lc rgb '#e31a1c' title 'limit {}'\n",
        log_y ? "set logscale y\n" : "unset logscale y\n",
        GnuplotQuoted(fmt::format("{} against the limit on {}", binding, spec)),
        GnuplotQuoted(spec + " limit"), GnuplotQuoted(binding), GnuplotQuoted(spec),
        GnuplotQuoted(binding), first->binding_limit, Value(first->binding_limit));
  }
  panels += "unset multiplot\n";
  GnuplotFigure figure;
  figure.name = "trade_off";
  figure.width = 720;
  figure.height = 300 * static_cast<int>(relaxed.size());
  figure.settings = "set datafile separator ','\n";
  figure.body = panels;
  const std::string gp = FigureScript(figure);
  return DrawWithGnuplot(folder, {{"trade_off.csv", csv}, {"trade_off.gp", gp}});
}

}  // namespace gearsim::sim
