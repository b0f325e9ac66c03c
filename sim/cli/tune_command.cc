// gearsim design tune: the scene's controller structure tuned to its specs on the loop as it
// runs, the trade-off when they bind, and with --verify the Bullet runs.

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "sim/cli/command_support.h"
#include "sim/cli/commands.h"
#include "sim/cli/exit_codes.h"
#include "sim/design/tune_report.h"
#include "sim/design/tune_verify.h"
#include "sim/scenario/scenario_loader.h"

namespace gearsim::cli {
namespace {

struct TuneOptions {
  std::string scene = "scenes/maglev_cascade.yaml";
  std::vector<std::string> overrides;
  sim::TuneRequest request;  // the library's defaults
  std::string write_scene, out;
  bool verify = false;
  double play_deg = 1.0;  // the servo's hunting comparison in --verify
  std::string objective = request.least_energy ? "least-energy" : "most-headroom";
};

// One line per search: where the search is, and the best so far (the largest excess ln(value /
// limit) over what the phase minimizes; "all held": every limit of the phase holds).
void ShowSearch(const sim::TuneProgress& p) {
  const int width = 20;
  const int filled = width * p.search / std::max(p.searches, 1);
  std::cerr << fmt::format(
      "{:<40} [{}{}] {}/{}  evaluations {:>6}  this search {:+.4f}  best {:+.4f}{}\n", p.phase,
      std::string(filled, '#'), std::string(width - filled, '.'), p.search, p.searches,
      p.evaluations, p.search_worst, p.best_worst, p.best_met ? "  (all held)" : "");
}

// The search's knobs, for an expert: how many starts and evaluations, the trade-off front, the
// seed and the span of the gains.
void AddSearchOptions(CLI::App* c, sim::TuneRequest& request) {
  const std::string kSearch = "Search (expert)";
  c->add_option("--searches", request.searches,
                "COBYLA searches: from the scene's controller, then the scan's best")
      ->capture_default_str()
      ->check(Within(1, 1000))
      ->group(kSearch);
  c->add_option("--scan", request.scan_points, "Halton points scanned for the starts")
      ->capture_default_str()
      ->check(Within(0, 1e6))
      ->group(kSearch);
  c->add_option("--evaluations", request.evaluations_per_search,
                "Loop evaluations per search at most")
      ->capture_default_str()
      ->check(Within(10, 1e6))
      ->group(kSearch);
  c->add_option("--front-points", request.front_points,
                "Points of the trade-off front per relaxed spec, when the specs bind")
      ->capture_default_str()
      ->check(Within(2, 100))
      ->group(kSearch);
  c->add_option("--front-relaxation", request.front_relaxation,
                "The trade-off relaxes a spec's limit from 1x up to this x its bound")
      ->capture_default_str()
      ->check(Within(1, 100, true))
      ->group(kSearch);
  c->add_option("--seed", request.seed, "Shifts the scan: the same seed, the same controller")
      ->capture_default_str()
      ->check(Within(0, 2147483647))
      ->group(kSearch);
  c->add_option("--span", request.span_decades,
                "Gains searched within this many decades of the scene's")
      ->capture_default_str()
      ->check(Within(0, 6, true))
      ->group(kSearch);
}

int Tune(const TuneOptions& o);

}  // namespace

Command AddTuneCommand(CLI::App& design) {
  auto options = std::make_shared<TuneOptions>();
  TuneOptions& o = *options;
  CLI::App* c = design.add_subcommand(
      "tune",
      "Tune the scene's controller structure (PID gains and filter; the cascade's gains, zeros "
      "and poles) until every spec of metrics.specs holds on the loop as it runs (the scene's "
      "controller code at the control period against the plant's ZOH model, with the command's "
      "limits) with the sampled loop at least --min-distance from -1; or say which specs bind and "
      "write the trade-off. NLopt's COBYLA from a Halton scan; deterministic for a seed.");
  c->add_option("scene", o.scene, "Scene whose controller structure and specs are tuned")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  AddOverrides(c, o.overrides, "Override a key of the scene (repeatable)");
  c->add_option("--structure", o.request.structure,
                "pid, pi, pd, p (a PID scene); cascade or cascade:Z1/P1,Z2/P2 (zeros/poles of C1 "
                "and C2, e.g. cascade:1/3,2/2 adds two roll-off poles to C1); auto: the scene's, "
                "then one added corner at a time (a pole, a lead/lag, two poles) until every spec "
                "holds. Default: the scene's");
  c->add_option("--min-distance", o.request.min_distance,
                "Least distance of the sampled loop L(e^jwT) from -1 (0.5: gain margin >= 6 dB, "
                "phase margin >= 29 deg)")
      ->capture_default_str()
      ->check(Within(0, 1, true, true));
  c->add_option("--objective", o.objective,
                "least-energy: once every spec holds with --headroom to spare, the least control "
                "energy; most-headroom: the largest common factor to spare on every spec")
      ->check(CLI::IsMember({"least-energy", "most-headroom"}))
      ->capture_default_str();
  c->add_option("--headroom", o.request.headroom,
                "With least-energy: each spec held to limit / this (1.25: 20 % inside)")
      ->capture_default_str()
      ->check(Within(1, 100));
  AddSearchOptions(c, o.request);
  c->add_flag("!--no-explain", o.request.explain,
              "When the specs cannot all be met, skip the binding specs and the trade-off");
  c->add_option("--write-scene", o.write_scene, "Write the tuned scene to FILE")
      ->check(kOutputPath);
  c->add_option("--out", o.out,
                "Folder of the trade-off (trade_off.csv, .png, .svg) when the specs bind "
                "(default out/tune_<scene name>)")
      ->check(kOutputPath);
  c->add_flag("--verify", o.verify,
              "Run the scene's and the tuned controller in the Bullet simulation, every spec "
              "judged by the run (tones for the attenuation bands; servo: also with --play)");
  c->add_option("--play", o.play_deg,
                "Motor-load play (deg) of the servo's hunting comparison in --verify; 0: none")
      ->capture_default_str()
      ->check(Within(0, 10));
  return {c, [options] { return Tune(*options); }};
}

namespace {

// The request's fields the options below set, for the library's errors.
const std::vector<FieldFlag> kTuneFlags = {{"structure", "--structure"},
                                           {"min_distance", "--min-distance"},
                                           {"searches", "--searches"},
                                           {"scan_points", "--scan"},
                                           {"evaluations_per_search", "--evaluations"},
                                           {"front_points", "--front-points"},
                                           {"front_relaxation", "--front-relaxation"},
                                           {"headroom", "--headroom"}};

int Tune(const TuneOptions& o) {
  return RunGuarded(
      [&] {
        sim::TuneRequest request = o.request;
        request.least_energy = o.objective == "least-energy";
        const sim::ScenarioConfig base = sim::LoadScenario(o.scene, o.overrides);
        const sim::TuneOutcome outcome =
            NamingFlags("gearsim design tune", "TuneRequest", kTuneFlags,
                        [&] { return sim::Tune(base, request, ShowSearch); });
        const std::string report = sim::TuneReport(base, request, outcome);
        std::cout << report;
        const std::string tuned_yaml = sim::TunedScene(base, outcome, report);
        if (!o.write_scene.empty()) {
          WriteText(o.write_scene, tuned_yaml);
          std::cout << fmt::format("wrote      {}\n", o.write_scene);
        }
        if (!outcome.front.empty()) {
          const std::string folder = o.out.empty() ? "out/tune_" + base.name : o.out;
          std::filesystem::create_directories(folder);
          const std::string problem = sim::WriteTradeOff(folder, outcome);
          std::cout << fmt::format(
              "trade-off  {}/trade_off.csv{}\n", folder,
              problem.empty() ? ", trade_off.png, trade_off.svg" : " (not drawn: " + problem + ")");
        }
        bool passed = outcome.best.met;
        if (o.verify) {
          const std::string label = o.write_scene.empty() ? "(tuned scene)" : o.write_scene;
          const sim::Verification v =
              sim::VerifyTuned(base, tuned_yaml, label, outcome, o.play_deg);
          std::cout << sim::VerificationReport(base, outcome, v);
          passed = passed && v.tuned_passed;
        }
        return passed ? kExitDone : kExitSpecsNotMet;
      },
      std::cerr);
}

}  // namespace
}  // namespace gearsim::cli
