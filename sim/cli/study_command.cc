// gearsim study backlash: the play (or a gear tolerance) swept for servo controllers, with the
// exact map's and the describing function's predictions beside the runs.

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "sim/cli/command_support.h"
#include "sim/cli/commands.h"
#include "sim/cli/exit_codes.h"
#include "sim/core/errors.h"
#include "sim/study/cycle_map_report.h"
#include "sim/study/study.h"

namespace gearsim::cli {
namespace {

struct StudyRequest {
  sim::StudyOptions options;  // the library's defaults
  std::vector<std::string> controllers;
  std::string play = "0:2:0.1", centre_error, thinning, runout, grade,
              set_point;  // START:STOP:STEP
  std::string map_gain_scale, map_restitution;
  std::string out = options.out.string();
  double max_cycle_deg = 0.0;
  CLI::Option* max_cycle = nullptr;  // given or not
  bool quiet = false;
};

// The scenes of --controllers, after the scenes given.
std::vector<std::string> ScenesOf(const StudyRequest& r) {
  std::vector<std::string> scenes = r.options.scenes;
  std::vector<std::string> controllers = r.controllers;
  if (scenes.empty() && controllers.empty()) controllers = {"pid", "feedforward", "integral"};
  for (const std::string& c : controllers) {
    const std::string scene = fmt::format("scenes/servo_{}.yaml", c);
    if (!std::filesystem::exists(scene)) {
      throw ConfigError("--controllers", "controllers",
                        fmt::format("{}: no {} here (run from the gearsim folder, or give the "
                                    "scene files)",
                                    c, scene));
    }
    scenes.push_back(scene);
  }
  return scenes;
}

int Study(const StudyRequest& r, const std::string& command_line) {
  return RunGuarded(
      [&] {
        sim::StudyOptions o = r.options;
        o.scenes = ScenesOf(r);
        // The swept quantity: the one given (CLI11 refuses two), else the play.
        const struct {
          const std::string& text;
          sim::StudyQuantity quantity;
          const char* flag;
          bool signed_values;
        } swept[] = {
            {r.centre_error, sim::StudyQuantity::kCentreDistanceError, "--centre-error-mm", true},
            {r.thinning, sim::StudyQuantity::kThinning, "--thinning-mm", false},
            {r.runout, sim::StudyQuantity::kRunout, "--runout-mm", false},
            {r.grade, sim::StudyQuantity::kGrade, "--grade", false},
            {r.set_point, sim::StudyQuantity::kSetPoint, "--set-point-deg", true}};
        o.values = sim::ParseSweepRange(r.play, "--play-deg", false);
        for (const auto& q : swept) {
          if (q.text.empty()) continue;
          o.quantity = q.quantity;
          o.values = sim::ParseSweepRange(q.text, q.flag, q.signed_values);
        }
        o.out = r.out;
        o.command_line = command_line;
        ProgressMeter meter;
        if (!r.quiet) o.progress = std::ref(meter);
        if (!r.map_gain_scale.empty()) {
          o.map_gain_scales = sim::ParseSweepRange(r.map_gain_scale, "--map-gain-scale", false);
        }
        if (!r.map_restitution.empty()) {
          o.map_restitutions = sim::ParseSweepRange(r.map_restitution, "--map-restitution", false);
        }
        if (r.max_cycle->count() > 0) o.max_cycle_deg = r.max_cycle_deg;
        const sim::StudyResult result = sim::RunBacklashStudy(o);
        if (r.quiet) return sim::ExitCodeOf(result);
        std::cout << fmt::format("{} controllers x {} values of {} x 2 runs\nworst case {}\n",
                                 o.scenes.size(), o.values.size(), sim::SweptKeyOf(o).keys_text(),
                                 result.worst_case);
        std::cout << fmt::format(
            "wrote      {0}/report.md, {0}/report.html, {0}/summary.csv, {0}/plots/\n", r.out);
        if (result.worst_video) {
          std::cout << fmt::format("wrote      {}\n", result.worst_video->string());
        }
        for (const sim::ToleranceAnswer& t : result.tolerances) {
          std::cout << fmt::format("tolerance  {}\n", sim::ToleranceText(o, t));
        }
        return sim::ExitCodeOf(result);
      },
      std::cerr);
}

void AddSweptQuantity(CLI::App* backlash, StudyRequest& r) {
  std::vector<CLI::Option*> quantities;
  auto quantity = [&](const char* flag, std::string& value, const std::string& help) {
    CLI::Option* option = backlash->add_option(flag, value, help);
    for (CLI::Option* other : quantities) option->excludes(other);
    quantities.push_back(option);
    return option;
  };
  quantity("--play-deg", r.play, "START:STOP:STEP, deg at the driven wheel")->capture_default_str();
  quantity("--centre-error-mm", r.centre_error,
           "Sweep the mesh's centre-distance error instead (law teeth), START:STOP:STEP in mm, "
           "e.g. -0.02:0.06:0.01; the play is computed");
  quantity("--thinning-mm", r.thinning,
           "Sweep the tooth thinning of the mesh's outer wheel instead (motor gear for "
           "motor_load, sensor gear for load_sensor; law teeth), START:STOP:STEP in mm");
  quantity("--runout-mm", r.runout,
           "Sweep the radial runout F_r of --wheels instead (law teeth), START:STOP:STEP in mm, "
           "e.g. 0:0.04:0.005; the play at the set point is computed, --max-cycle-deg answers "
           "for every set point of the revolution");
  quantity("--grade", r.grade,
           "Sweep the ISO 1328-1 accuracy grade of --wheels instead (law teeth), START:STOP:STEP "
           "of whole classes 1 to 11, e.g. 5:10:1: each sets its runout and single pitch "
           "deviation; --max-cycle-deg answers for every set point of the revolution");
  quantity("--set-point-deg", r.set_point,
           "Sweep the set point instead (a step reference's amplitude_deg, load angle), "
           "START:STOP:STEP in deg, e.g. 0:360:30: where on the revolution the load rests");
  backlash->add_option("--mesh", r.options.mesh, "The mesh whose play is swept")
      ->check(CLI::IsMember({"motor_load", "load_sensor"}))
      ->capture_default_str();
  backlash
      ->add_option("--wheels", r.options.wheels,
                   "The wheels whose runout or grade is swept (motor, load, sensor; of the "
                   "mesh), default both wheels of the mesh")
      ->delimiter(',')
      ->check(CLI::IsMember({"motor", "load", "sensor"}));
}

void AddMapOptions(CLI::App* backlash, StudyRequest& r) {
  const std::string group = "Exact-map analyses";
  backlash
      ->add_option("--map-gain-scale", r.map_gain_scale,
                   "Also map the predicted cycle (exact map) over the swept values and these "
                   "controller gain scales, START:STOP:STEP, e.g. 0.5:2:0.1 (plots/map_gain_*)")
      ->group(group);
  backlash
      ->add_option("--map-restitution", r.map_restitution,
                   "Also map it over the swept values and these restitutions of the swept mesh, "
                   "START:STOP:STEP, e.g. 0:0.9:0.1 (plots/map_restitution_*)")
      ->group(group);
  r.max_cycle = backlash
                    ->add_option("--max-cycle-deg", r.max_cycle_deg,
                                 "The tolerance answer: per controller, the largest swept value "
                                 "whose predicted cycle stays below this peak to peak (deg of "
                                 "load angle), by bisection on the exact map, confirmed by a "
                                 "Bullet run (tolerance.csv); for --runout-mm and --grade at "
                                 "every set point of the revolution (the coarsest grade)")
                    ->check(Within(0, 3600, true))
                    ->group(group);
}

}  // namespace

Command AddBacklashStudyCommand(CLI::App& study, const std::string& command_line) {
  auto r = std::make_shared<StudyRequest>();
  sim::StudyOptions& o = r->options;
  CLI::App* backlash = study.add_subcommand(
      "backlash",
      "Sweep the gear play for one or more servo controllers: every point as the scene is and "
      "after a seeded load kick; limit cycles in the late window next to the describing "
      "function's prediction; writes DIR/summary.csv, DIR/plots/ (gnuplot PNG + SVG and their "
      ".gp scripts), DIR/report.md and DIR/report.html (one offline page, the SVG plots inline). "
      "Resumable like batch.");
  backlash->add_option("scenes", o.scenes, "Servo scenes, one per controller")
      ->check(CLI::ExistingFile);
  backlash
      ->add_option("--controllers", r->controllers,
                   "Shorthand for scenes/servo_<name>.yaml, e.g. pid,feedforward,integral (the "
                   "default when no scene is given)")
      ->delimiter(',');
  AddSweptQuantity(backlash, *r);
  backlash
      ->add_option("--kick-deg-s", o.kick_deg_s,
                   "Load kick size: uniform in [0.5, 1] of this, random sign (seeded)")
      ->capture_default_str()
      ->check(Within(0, 1e5, true));
  backlash->add_option("--seed", o.seed, "Seed of the kicks")
      ->capture_default_str()
      ->check(Within(0, 2147483647));
  backlash
      ->add_option("--window-s", o.window_s,
                   "Late window: the last this many seconds (at least 0.1: a few periods of a "
                   "cycle)")
      ->capture_default_str()
      ->check(Within(0.1, 1e7));
  backlash->add_option("-j,--jobs", o.jobs, kJobsHelp)->check(kJobs);
  backlash->add_option("--out", r->out, "Report folder")->capture_default_str()->check(kOutputPath);
  backlash->add_flag("--video-worst", o.video_worst, "Export DIR/worst.mp4 of the worst case");
  backlash->add_flag("-q,--quiet", r->quiet, "Print nothing on success (no progress, no summary)");
  AddMapOptions(backlash, *r);
  AddOverrides(backlash, o.overrides, "Override a key of every scene (repeatable)");
  return {backlash, [r, command_line] { return Study(*r, command_line); }};
}

}  // namespace gearsim::cli
