// The gearsim command line.

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "sim/analysis/analysis.h"
#include "sim/analysis/loop_response.h"
#include "sim/batch/batch.h"
#include "sim/cli/exit_codes.h"
#include "sim/cli/option_checks.h"
#include "sim/cli/tune_command.h"
#include "sim/core/errors.h"
#include "sim/core/files.h"
#include "sim/core/text.h"
#include "sim/core/version.h"
#include "sim/design/design.h"
#include "sim/run/run_outputs.h"
#include "sim/run/run_plot.h"
#include "sim/run/video_export.h"
#include "sim/scenario/plant_descriptor.h"
#include "sim/scenario/scenario_loader.h"
#include "sim/study/cycle_map_report.h"
#include "sim/study/study.h"

namespace {

// What `run` draws, when it draws: --video, --frames and their settings.
struct PictureOptions {
  std::string video, frames, size = "1280x720", camera, antialias = "edge", gl;
  int fps = 30, crf = 23, samples = 4;
  std::string preset = "veryfast";
  double slow_motion = 1.0;
  long max_frames = 100000;
};

gearsim::sim::ExportOptions ExportFrom(const PictureOptions& p,
                                       const gearsim::sim::ScenarioConfig& config) {
  using gearsim::ConfigError;
  gearsim::sim::ExportOptions e;
  if (!p.video.empty()) e.video = p.video;
  if (!p.frames.empty()) e.frames = p.frames;
  int width = 0, height = 0;
  char x = 0;
  std::istringstream size(p.size);
  if (!(size >> width >> x >> height) || x != 'x' || !size.eof() || width < 16 || height < 16 ||
      width % 2 || height % 2) {
    throw ConfigError("--size " + p.size, "size", "expected WIDTHxHEIGHT, even, e.g. 1280x720");
  }
  e.video_settings = {width, height, p.fps, p.crf, p.preset};
  if (p.fps < 1 || p.fps > 240) throw ConfigError("--fps", "fps", "expected 1..240");
  if (p.crf < 0 || p.crf > 51) throw ConfigError("--crf", "crf", "expected 0..51");
  if (!(p.slow_motion >= 1e-3 && p.slow_motion <= 1e4)) {
    throw ConfigError("--slow-motion", "slow_motion",
                      fmt::format("expected a number in [0.001, 10000], got {}", p.slow_motion));
  }
  e.slow_motion = p.slow_motion;
  if (p.max_frames < 1) throw ConfigError("--max-frames", "max_frames", "expected >= 1");
  e.max_frames = p.max_frames;
  if (p.samples < 0 || p.samples > 16) throw ConfigError("--samples", "samples", "expected 0..16");
  e.samples = p.antialias == "msaa" ? p.samples : 0;
  e.edge_filter = p.antialias == "edge";
  e.camera = config.camera;
  e.gl = config.gl;
  if (p.gl == "osmesa") e.gl = gearsim::GlBackend::kOsMesa;
  if (p.gl == "egl") e.gl = gearsim::GlBackend::kEgl;
  if (p.camera == "front") e.camera.preset = gearsim::CameraPreset::kFront;
  if (p.camera == "top") e.camera.preset = gearsim::CameraPreset::kTop;
  if (p.camera == "iso") e.camera.preset = gearsim::CameraPreset::kIso;
  return e;
}

// Draws the runs' plots and says where they are, or why gnuplot could not draw them (the
// script and the data stay, and the command still succeeds: the results are written).
void DrawPlots(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out,
               bool quiet, const gearsim::sim::TimeWindow& window = {}) {
  const gearsim::sim::RunPlot plot = gearsim::sim::PlotRuns(dirs, out, window);
  if (!plot.problem.empty()) {
    std::cerr << fmt::format("warning: no plot drawn: {}; the script is {}\n", plot.problem,
                             plot.script.string());
  } else if (!quiet) {
    std::cout << fmt::format("wrote      {}, {} ({} panels), {}\n", plot.png.string(),
                             plot.svg.string(), plot.panels.size(), plot.script.string());
  }
}

int RunCommand(const std::string& scene, const std::string& out_dir,
               const std::vector<std::string>& overrides, bool quiet,
               const PictureOptions& pictures, bool plot) {
  using namespace gearsim;
  return gearsim::cli::RunGuarded(
      [&] {
        const sim::ScenarioConfig config = sim::LoadScenario(scene, overrides);
        for (const std::string& w : config.warnings) std::cerr << "warning: " << w << "\n";
        const bool draw = !pictures.video.empty() || !pictures.frames.empty();
        sim::ExportStats stats;
        const sim::RunResult result =
            draw ? sim::RunScenarioWithPictures(config, ExportFrom(pictures, config), &stats)
                 : sim::RunScenario(config);
        sim::WriteRunOutputs(out_dir, config, result);
        if (!quiet) {
          std::cout << sim::Summary(config, result);
          std::cout << fmt::format("wrote      {}/timeseries.csv, {}/metrics.json\n", out_dir,
                                   out_dir);
          if (!pictures.video.empty()) std::cout << fmt::format("wrote      {}\n", pictures.video);
          if (!pictures.frames.empty()) {
            std::cout << fmt::format("wrote      {}/frame_*.png\n", pictures.frames);
          }
          if (draw) {
            std::cout << fmt::format("frames     {} ({:.1f} fps drawn; {})\n", stats.frames,
                                     stats.frames / std::max(stats.render_s, 1e-9), stats.renderer);
          }
        }
        if (plot) DrawPlots({out_dir}, out_dir, quiet);
        return result.metrics.passed ? gearsim::kExitDone : gearsim::kExitSpecsNotMet;
      },
      std::cerr);
}

int PlotCommand(const std::vector<std::string>& dirs, const std::string& out,
                const std::string& time) {
  return gearsim::cli::RunGuarded(
      [&] {
        const gearsim::sim::TimeWindow window = time.empty()
                                                    ? gearsim::sim::TimeWindow{}
                                                    : gearsim::sim::ParseTimeWindow(time, "--time");
        DrawPlots({dirs.begin(), dirs.end()}, out.empty() ? dirs.front() : out, false, window);
        return 0;
      },
      std::cerr);
}

int AnalyzeCommand(const std::string& scene, const std::vector<std::string>& overrides, bool json,
                   const std::string& bode) {
  using namespace gearsim;
  return gearsim::cli::RunGuarded(
      [&] {
        const sim::ScenarioConfig config = sim::LoadScenario(scene, overrides);
        const sim::Analysis analysis = sim::AnalyzeScenario(config);
        if (!bode.empty()) {
          sim::WriteBode(bode, sim::LoopOf(config),
                         10.0 * sim::DescriptorOf(config).lowest_frequency_rad_s());
        }
        std::cout << (json ? sim::ToJson(analysis).dump(2) + "\n" : sim::AnalysisReport(analysis));
        if (!bode.empty() && !json) std::cout << fmt::format("wrote      {}\n", bode);
        return 0;
      },
      std::cerr);
}

// Loads the base scene, designs, writes the scene, and with `verify` runs it at once.
int DesignCommand(const std::string& scene, const std::vector<std::string>& overrides,
                  const gearsim::sim::DesignRequest& request, const std::string& write_scene,
                  bool verify) {
  using namespace gearsim;
  return gearsim::cli::RunGuarded(
      [&] {
        const sim::ScenarioConfig base = sim::LoadScenario(scene, overrides);
        const sim::DesignOutcome outcome = sim::Design(base, request);
        std::cout << outcome.report;
        if (!write_scene.empty()) {
          const std::filesystem::path folder = std::filesystem::path(write_scene).parent_path();
          if (!folder.empty()) std::filesystem::create_directories(folder);
          WriteFileAtomically(write_scene, outcome.scene_yaml);
          std::cout << fmt::format("wrote      {}\n", write_scene);
        }
        if (!verify) return 0;
        const std::string label = write_scene.empty() ? "(designed scene)" : write_scene;
        const sim::ScenarioConfig designed = sim::LoadScenarioText(outcome.scene_yaml, label);
        const sim::RunResult result = sim::RunScenario(designed);
        std::cout << "\nverify: the Bullet run of the designed scene\n"
                  << sim::Summary(designed, result);
        if (result.metrics.passed) return 0;
        std::cout << (request.kind == sim::DesignKind::kPid
                          ? "hint       the frequency method places one crossing of a "
                            "second-order loop; the real loop (the PI zero, the D filter, the "
                            "amplifier's limit) can miss the specs. Scale the gains (--retune "
                            "KP,KI,KD; the lab's 9,10,4.5), or search them on the loop as it runs: "
                            "gearsim design tune SCENE\n"
                          : "hint       the poles are placed on the nominal linear model; the "
                            "observer, the amplifier's limit and any model error move the step. "
                            "Try another --settling-time or --damping\n");
        return gearsim::kExitSpecsNotMet;
      },
      std::cerr);
}

// Progress on stderr, a bar on a terminal and plain lines otherwise: done/total, the rate of the
// runs this command ran (the points a resumed batch found done are said once, before its first
// run, and kept out of the rate), and the time left at that rate.
class ProgressMeter {
 public:
  void operator()(const gearsim::sim::Progress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (!started_) {
      started_ = true;
      start_ = now;
    }
    const bool ran = p.done > p.already_done;
    if (!resumed_said_ && (ran || p.done == p.total)) {
      resumed_said_ = true;
      if (p.already_done > 0) {
        std::cerr << fmt::format("resuming: {} of {} already done\n", p.already_done, p.total);
      }
    }
    if (!ran) return;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = (p.done - p.already_done) / std::max(elapsed, 1e-9);
    const double eta = (p.total - p.done) / rate;
    if (isatty(STDERR_FILENO)) {
      const int width = 30;
      const int filled = static_cast<int>(width * p.done / std::max<std::size_t>(p.total, 1));
      std::cerr << fmt::format("\r[{}{}] {}/{}  {:.2f} runs/s  ETA {:.0f} s ",
                               std::string(filled, '='), std::string(width - filled, ' '), p.done,
                               p.total, rate, eta)
                << (p.done == p.total ? "\n" : "") << std::flush;
    } else {
      std::cerr << fmt::format("{}/{} done, {:.2f} runs/s, ETA {:.0f} s\n", p.done, p.total, rate,
                               eta);
    }
  }

 private:
  bool started_ = false, resumed_said_ = false;
  std::chrono::steady_clock::time_point start_;
};

void PrintCounts(const gearsim::sim::BatchCounts& c, const std::string& out) {
  std::cout << fmt::format(
      "{} points: {} ok, {} spec_failed, {} diverged, {} invalid, {} error ({} already done)\n"
      "wrote      {}/summary.csv, {}/manifest.json, {}/report.md, {}/report.html\n",
      c.total, c.ok, c.spec_failed, c.diverged, c.invalid, c.error, c.skipped, out, out, out, out);
}

struct BatchArguments {
  std::string sweep_file, out = "out/batch", shard = "1/1";
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool save_runs = false, quiet = false;
  double point_timeout_s = 0.0;
};

int BatchCommand(const BatchArguments& a) {
  using namespace gearsim;
  return gearsim::cli::RunGuarded(
      [&] {
        sim::BatchOptions options;
        options.shard = sim::ParseShard(a.shard);
        const sim::Sweep sweep = sim::LoadSweep(a.sweep_file);
        ProgressMeter meter;
        options.out = a.out;
        options.jobs = a.jobs;
        options.save_runs = a.save_runs;
        options.point_timeout_s = a.point_timeout_s;
        if (!a.quiet) options.progress = std::ref(meter);
        const sim::BatchCounts counts = sim::RunBatch(sweep, options);
        if (!a.quiet) PrintCounts(counts, a.out);
        return sim::ExitCodeOf(counts);
      },
      std::cerr);
}

int MergeCommand(const std::vector<std::string>& dirs, const std::string& out) {
  using namespace gearsim;
  return gearsim::cli::RunGuarded(
      [&] {
        const sim::BatchCounts counts = sim::MergeBatches({dirs.begin(), dirs.end()}, out);
        PrintCounts(counts, out);
        return sim::ExitCodeOf(counts);
      },
      std::cerr);
}

struct StudyArguments {
  std::vector<std::string> scenes, controllers, overrides;
  std::string play = "0:2:0.1", centre_error, thinning, mesh = "motor_load";
  std::string out = "out/backlash_study";
  std::string map_gain_scale, map_restitution;
  double max_cycle_deg = 0.0;
  bool max_cycle_given = false;
  double kick_deg_s = 20.0, window_s = 1.5;
  std::uint64_t seed = 1;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool video_worst = false, quiet = false;
};

int StudyCommand(const StudyArguments& a, const std::string& command_line) {
  using namespace gearsim;
  return gearsim::cli::RunGuarded(
      [&] {
        sim::StudyOptions o;
        o.scenes = a.scenes;
        std::vector<std::string> controllers = a.controllers;
        if (o.scenes.empty() && controllers.empty())
          controllers = {"pid", "feedforward", "integral"};
        for (const std::string& c : controllers) {
          const std::string scene = fmt::format("scenes/servo_{}.yaml", c);
          if (!std::filesystem::exists(scene)) {
            throw ConfigError(
                "--controllers", "controllers",
                fmt::format("{}: no {} here (run from the gearsim folder, or give the "
                            "scene files)",
                            c, scene));
          }
          o.scenes.push_back(scene);
        }
        if (!a.centre_error.empty()) {
          o.quantity = sim::StudyQuantity::kCentreDistanceError;
          o.values = sim::ParseSweepRange(a.centre_error, "--centre-error-mm", true);
        } else if (!a.thinning.empty()) {
          o.quantity = sim::StudyQuantity::kThinning;
          o.values = sim::ParseSweepRange(a.thinning, "--thinning-mm", false);
        } else {
          o.values = sim::ParseSweepRange(a.play, "--play-deg", false);
        }
        o.mesh = a.mesh;
        o.overrides = a.overrides;
        o.kick_deg_s = a.kick_deg_s;
        o.seed = a.seed;
        o.window_s = a.window_s;
        o.jobs = a.jobs;
        o.out = a.out;
        o.video_worst = a.video_worst;
        o.command_line = command_line;
        ProgressMeter meter;
        if (!a.quiet) o.progress = std::ref(meter);
        if (!a.map_gain_scale.empty()) {
          o.map_gain_scales = sim::ParseSweepRange(a.map_gain_scale, "--map-gain-scale", false);
        }
        if (!a.map_restitution.empty()) {
          o.map_restitutions = sim::ParseSweepRange(a.map_restitution, "--map-restitution", false);
        }
        if (a.max_cycle_given) o.max_cycle_deg = a.max_cycle_deg;
        const sim::StudyResult r = sim::RunBacklashStudy(o);
        if (a.quiet) return sim::ExitCodeOf(r);
        std::cout << fmt::format("{} controllers x {} values of {} x 2 runs\nworst case {}\n",
                                 o.scenes.size(), o.values.size(),
                                 sim::SweptKeyOf(o.quantity, o.mesh).key, r.worst_case);
        std::cout << fmt::format(
            "wrote      {0}/report.md, {0}/report.html, {0}/summary.csv, {0}/plots/\n", a.out);
        if (r.worst_video) std::cout << fmt::format("wrote      {}\n", r.worst_video->string());
        for (const sim::ToleranceAnswer& t : r.tolerances) {
          std::cout << fmt::format("tolerance  {}\n", sim::ToleranceText(o, t));
        }
        return sim::ExitCodeOf(r);
      },
      std::cerr);
}

using gearsim::cli::kOutputPath;
using gearsim::cli::Within;
// Worker processes: a machine has at least one core, and no machine here a thousand.
const CLI::Validator kJobs = Within(1, 1024);

struct DesignOptions {
  std::string scene;
  std::vector<std::string> overrides;
  gearsim::sim::DesignRequest request;
  std::vector<double> retune;
  double damping = 0.0, phase_margin_deg = 0.0, derivative_filter_s = 0.0;
  std::string write_scene;
  bool verify = false;
  CLI::App* command = nullptr;
};

void AddDesignCommand(CLI::App* design, const std::string& name, const std::string& help,
                      gearsim::sim::DesignKind kind, const std::string& default_scene,
                      DesignOptions& o) {
  const bool pid = kind == gearsim::sim::DesignKind::kPid;
  o.request.kind = kind;
  o.scene = default_scene;
  o.request.settling_time_s = pid ? 0.3 : 0.15;
  o.request.overshoot_pct = pid ? 5.0 : 10.0;
  CLI::App* c = design->add_subcommand(name, help);
  o.command = c;
  c->add_option("scene", o.scene, "Base scenario: its plant, loop timing, reference, disturbance")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  c->add_option("--set", o.overrides, "Override a key of the base scenario (repeatable)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  c->add_option("--settling-time", o.request.settling_time_s, "t_s in s")
      ->capture_default_str()
      ->check(Within(0, 1e4, true));
  c->add_option("--overshoot", o.request.overshoot_pct, "Overshoot limit in % (judged by --verify)")
      ->capture_default_str()
      ->check(Within(0, 100, true, true));
  c->add_option("--damping", o.damping,
                pid ? "xi (default: from the overshoot)" : "xi of the dominant poles (default 0.6)")
      ->check(Within(0, 1, true, true));
  c->add_option("--band", o.request.settling_band_pct,
                pid ? "Settling band in % of r (default 1)" : "Settling band in % of r (default 5)")
      ->check(Within(0, 100, true));
  if (pid) {
    c->add_option("--phase-margin", o.phase_margin_deg,
                  "m_phi in deg (default: the second-order loop's for xi)")
        ->check(Within(0, 180, true, true));
    c->add_option("--alpha", o.request.alpha, "tau_L = alpha / w_a_min, alpha in [1/10, 1/3]")
        ->capture_default_str()
        ->check(Within(0, 1, true));
    c->add_option("--b", o.request.derivative_ratio, "kd = kp^2 / (b ki), b >= 4")
        ->capture_default_str()
        ->check(Within(4, 1e6));
    c->add_option("--retune", o.retune,
                  "Factors on kp,ki,kd after the design (the lab's: 9,10,4.5)")
        ->delimiter(',')
        ->expected(3)
        ->check(Within(0, 1e4, true));
    c->add_option("--derivative-filter", o.derivative_filter_s,
                  "tau_L in s instead of alpha / w_a_min (the lab's: 0.001)")
        ->check(Within(0, 10, true));
  } else {
    c->add_option("--observer-speedup", o.request.observer_speedup,
                  "Observer poles = this x the slowest closed-loop poles")
        ->capture_default_str()
        ->check(Within(0, 1e3, true));
  }
  c->add_option("--write-scene", o.write_scene, "Write the designed scene to FILE")
      ->check(kOutputPath);
  c->add_flag("--verify", o.verify,
              "Run the designed scene in the simulation and judge each spec (exit 1 if one fails)");
}

// The optional options that were given on the command line.
gearsim::sim::DesignRequest Completed(const DesignOptions& o) {
  gearsim::sim::DesignRequest r = o.request;
  if (o.command->count("--damping")) r.damping = o.damping;
  if (o.command->get_option_no_throw("--phase-margin") && o.command->count("--phase-margin"))
    r.phase_margin_deg = o.phase_margin_deg;
  if (o.command->get_option_no_throw("--derivative-filter") &&
      o.command->count("--derivative-filter"))
    r.derivative_filter_s = o.derivative_filter_s;
  if (o.retune.size() == 3) {
    r.retune_kp = o.retune[0];
    r.retune_ki = o.retune[1];
    r.retune_kd = o.retune[2];
  }
  return r;
}

// The scene file and its --set overrides, shared by the subcommands.
void AddSceneOptions(CLI::App* command, std::string& scene, std::vector<std::string>& overrides) {
  command->add_option("scene", scene, "Scenario YAML file (see scenes/README.md)")
      ->required()
      ->check(CLI::ExistingFile);
  command
      ->add_option("--set", overrides,
                   "Override a scenario key, e.g. --set controller.kp=12 (repeatable; same "
                   "validation as the file)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) must fail the write that crosses it, with a message naming the
  // file, as a full disk does; by default SIGXFSZ would kill the process without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "gearsim: a DC servo with a backlashed three-wheel gear train and a magnetically levitated\n"
      "ball, simulated in Bullet and closed by real controllers at every control step.\n\n"
      "Example:\n  gearsim run scenes/servo_pid.yaml --out out/servo_pid\n"
      "  gearsim run scenes/servo_pid.yaml --set plant.meshes.motor_load.backlash_deg=1\n"
      "  gearsim analyze scenes/maglev_cascade.yaml\n"
      "  gearsim design pid --damping 0.7 --phase-margin 65 --retune 9,10,4.5 --verify"};
  app.set_version_flag("--version", gearsim::Version());
  app.footer(gearsim::kExitCodesHelp);
  app.require_subcommand(1);

  // One subcommand runs, so they share the scene and its overrides.
  std::string scene;
  std::vector<std::string> overrides;
  std::string out_dir = "out";
  bool quiet = false;
  bool json = false;
  CLI::App* run = app.add_subcommand(
      "run",
      "Simulate one scenario: writes DIR/timeseries.csv and DIR/metrics.json and prints the "
      "metrics.");
  AddSceneOptions(run, scene, overrides);
  run->add_option("--out", out_dir, "Output folder")->capture_default_str()->check(kOutputPath);
  run->add_flag("-q,--quiet", quiet, "Print nothing on success");
  bool plot = false;
  run->add_flag("--plot", plot,
                "Also draw DIR/plot.png and DIR/plot.svg with gnuplot (the script DIR/plot.gp "
                "stays): see `gearsim plot`");
  PictureOptions pictures;
  run->add_option("--video", pictures.video, "Write an H.264 MP4 of the run (yuv420p)")
      ->check(kOutputPath);
  run->add_option("--frames", pictures.frames, "Write PNG frames to this folder")
      ->check(kOutputPath);
  run->add_option("--max-frames", pictures.max_frames,
                  "Refuse a video or frame folder of more frames (duration x fps x slow motion)")
      ->capture_default_str()
      ->check(Within(1, 1e9));
  run->add_option("--fps", pictures.fps, "Video frames per second")
      ->capture_default_str()
      ->check(Within(1, 240));
  run->add_option("--size", pictures.size, "Frame size WIDTHxHEIGHT")->capture_default_str();
  run->add_option("--slow-motion", pictures.slow_motion,
                  "Video seconds per simulated second (10: 0.1 s of run fills 1 s of video)")
      ->capture_default_str()
      ->check(Within(1e-3, 1e4));
  run->add_option("--antialias", pictures.antialias,
                  "edge: one sample per pixel and a post-process edge filter (on llvmpipe 1.4x "
                  "the frame time); msaa: --samples per pixel (4x: 2.5x the frame time, the "
                  "truest edges); none")
      ->check(CLI::IsMember({"edge", "msaa", "none"}))
      ->capture_default_str();
  run->add_option("--samples", pictures.samples, "MSAA samples per pixel, with --antialias msaa")
      ->capture_default_str()
      ->check(Within(0, 16));
  run->add_option("--crf", pictures.crf, "libx264 quality, 0..51 (lower: better, larger)")
      ->capture_default_str()
      ->check(Within(0, 51));
  run->add_option("--preset", pictures.preset, "libx264 speed preset")->capture_default_str();
  run->add_option("--gl", pictures.gl,
                  "Off-screen OpenGL back end, overriding the scene's render.gl (default osmesa): "
                  "osmesa, or egl (a surfaceless EGL display); both are Mesa's llvmpipe here")
      ->check(CLI::IsMember({"osmesa", "egl"}));
  run->add_option("--camera", pictures.camera,
                  "Camera preset, overriding the scene's render.camera")
      ->check(CLI::IsMember({"front", "top", "iso"}));

  std::vector<std::string> plot_dirs;
  std::string plot_out;
  CLI::App* plot_command = app.add_subcommand(
      "plot",
      "Draw run folders (gearsim run --out) as a scope would, one panel per quantity: the servo's "
      "reference and output with the settling band and the specs, the command before and after "
      "saturation, the current, and per mesh with play its gap and contact; the maglev's gap, "
      "command, coil current and force. Several folders overlay (runs with different play, "
      "say). Writes OUT/plot.png, OUT/plot.svg and the gnuplot script OUT/plot.gp.");
  plot_command->add_option("dirs", plot_dirs, "Run folders")
      ->required()
      ->check(CLI::ExistingDirectory);
  plot_command
      ->add_option("--out", plot_out, "Output folder (default: the run folder, when one is given)")
      ->check(kOutputPath);
  std::string plot_time;
  plot_command->add_option("--time", plot_time,
                           "The time axis, START:END in s, e.g. 0.9:1.6 (default: the whole run)");

  CLI::App* analyze = app.add_subcommand(
      "analyze",
      "The linear model of a scenario: plant, open-loop poles, reachability and observability, "
      "the loop with its controller (margins at every crossing, closed-loop poles, Nyquist count, "
      "stable gain bands); for the maglev also velocity feedback and the cascade's specs.");
  AddSceneOptions(analyze, scene, overrides);
  analyze->add_flag("--json", json, "Print the analysis as JSON");
  std::string bode;
  analyze
      ->add_option("--bode", bode,
                   "Write the frequency response (plant, open loop, sampled open loop; dB and "
                   "unwrapped deg) to FILE.csv")
      ->check(kOutputPath);

  CLI::App* design = app.add_subcommand(
      "design",
      "Design a controller from specs on a scene's linear model, print every step, write a ready "
      "scene (--write-scene) and run it (--verify).");
  design->require_subcommand(1);
  DesignOptions pid_design, place_design, integral_design;
  AddDesignCommand(
      design, "pid",
      "the frequency method of docs/model.md: xi and m_phi from the overshoot, w_a_min = 3 / (xi "
      "t_s), a and theta from P(j w_a), then kp, ki, kd, tau_L and Ka",
      gearsim::sim::DesignKind::kPid, "scenes/servo_pid.yaml", pid_design);
  AddDesignCommand(design, "place",
                   "State feedback with feedforward: dominant poles from t_s and xi, K by "
                   "Ackermann and by the eigenvector method, Nbar",
                   gearsim::sim::DesignKind::kPlace, "scenes/servo_feedforward.yaml", place_design);
  AddDesignCommand(design, "integral",
                   "Integral state feedback: poles -2 sigma +- j w_d and -3 sigma, K_I and K",
                   gearsim::sim::DesignKind::kIntegral, "scenes/servo_integral.yaml",
                   integral_design);
  gearsim::cli::TuneOptions tune;
  gearsim::cli::AddTuneCommand(design, tune);

  BatchArguments b;
  CLI::App* batch = app.add_subcommand(
      "batch",
      "Run every point of a sweep file in parallel processes; resumable (finished points are "
      "kept in DIR/runs/), writes DIR/summary.csv and DIR/manifest.json.");
  batch->add_option("sweep", b.sweep_file, "Sweep YAML file")->required()->check(CLI::ExistingFile);
  batch->add_option("-j,--jobs", b.jobs, "Worker processes")->capture_default_str()->check(kJobs);
  batch->add_option("--out", b.out, "Output folder")->capture_default_str()->check(kOutputPath);
  batch
      ->add_option("--shard", b.shard,
                   "Run only share K of N (points i with i % N == K-1); join with merge")
      ->capture_default_str();
  batch->add_flag("-q,--quiet", b.quiet, "Print nothing on success (no progress, no counts)");
  batch->add_flag("--save-runs", b.save_runs,
                  "Also write DIR/runs/<hash>/timeseries.csv and metrics.json per point");
  batch
      ->add_option("--point-timeout", b.point_timeout_s,
                   "Kill a point still running after this many seconds and record it as "
                   "'error: timeout' (0: 60 s + 1 ms per physics step of the point)")
      ->capture_default_str()
      ->check(Within(0, 1e7));

  std::vector<std::string> merge_dirs;
  std::string merge_out = "out/merged";
  CLI::App* merge = app.add_subcommand(
      "merge",
      "Join the folders of a sharded batch (gearsim batch --shard K/N) into one: result files, "
      "summary.csv as an unsharded batch writes it, manifest.json. Fails, writing nothing, if a "
      "point is missing or a folder is from another sweep.");
  merge->add_option("dirs", merge_dirs, "Batch folders")->required()->check(CLI::ExistingDirectory);
  merge->add_option("--out", merge_out, "Output folder")->capture_default_str()->check(kOutputPath);

  StudyArguments st;
  CLI::App* study = app.add_subcommand("study", "Sensitivity studies over many runs");
  study->require_subcommand(1);
  CLI::App* backlash = study->add_subcommand(
      "backlash",
      "Sweep the gear play for one or more servo controllers: every point as the scene is and "
      "after a seeded load kick; limit cycles in the late window next to the describing "
      "function's prediction; writes DIR/summary.csv, DIR/plots/ (gnuplot PNG + SVG and their "
      ".gp scripts), DIR/report.md and DIR/report.html (one offline page, the SVG plots inline). "
      "Resumable like batch.");
  backlash->add_option("scenes", st.scenes, "Servo scenes, one per controller")
      ->check(CLI::ExistingFile);
  backlash
      ->add_option("--controllers", st.controllers,
                   "Shorthand for scenes/servo_<name>.yaml, e.g. pid,feedforward,integral (the "
                   "default when no scene is given)")
      ->delimiter(',');
  CLI::Option* play_deg =
      backlash->add_option("--play-deg", st.play, "START:STOP:STEP, deg at the driven wheel")
          ->capture_default_str();
  CLI::Option* centre_error =
      backlash
          ->add_option("--centre-error-mm", st.centre_error,
                       "Sweep the mesh's centre-distance error instead (law teeth), "
                       "START:STOP:STEP in mm, e.g. -0.02:0.06:0.01; the play is computed")
          ->excludes(play_deg);
  backlash
      ->add_option("--thinning-mm", st.thinning,
                   "Sweep the tooth thinning of the mesh's outer wheel instead (motor gear for "
                   "motor_load, sensor gear for load_sensor; law teeth), START:STOP:STEP in mm")
      ->excludes(play_deg)
      ->excludes(centre_error);
  backlash->add_option("--mesh", st.mesh, "The mesh whose play is swept")
      ->check(CLI::IsMember({"motor_load", "load_sensor"}))
      ->capture_default_str();
  backlash
      ->add_option("--kick-deg-s", st.kick_deg_s,
                   "Load kick size: uniform in [0.5, 1] of this, random sign (seeded)")
      ->capture_default_str()
      ->check(Within(0, 1e5, true));
  backlash->add_option("--seed", st.seed, "Seed of the kicks")
      ->capture_default_str()
      ->check(Within(0, 2147483647));
  backlash
      ->add_option("--window-s", st.window_s,
                   "Late window: the last this many seconds (at least 0.1: a few periods of a "
                   "cycle)")
      ->capture_default_str()
      ->check(Within(0.1, 1e7));
  backlash->add_option("-j,--jobs", st.jobs, "Worker processes")
      ->capture_default_str()
      ->check(kJobs);
  backlash->add_option("--out", st.out, "Report folder")->capture_default_str()->check(kOutputPath);
  backlash->add_flag("--video-worst", st.video_worst, "Export DIR/worst.mp4 of the worst case");
  backlash->add_flag("-q,--quiet", st.quiet, "Print nothing on success (no progress, no summary)");
  backlash->add_option(
      "--map-gain-scale", st.map_gain_scale,
      "Also map the predicted cycle (exact map) over the swept values and these "
      "controller gain scales, START:STOP:STEP, e.g. 0.5:2:0.1 (plots/map_gain_*)");
  backlash->add_option(
      "--map-restitution", st.map_restitution,
      "Also map it over the swept values and these restitutions of the swept mesh, "
      "START:STOP:STEP, e.g. 0:0.9:0.1 (plots/map_restitution_*)");
  CLI::Option* max_cycle =
      backlash
          ->add_option("--max-cycle-deg", st.max_cycle_deg,
                       "The tolerance answer: per controller, the largest swept value whose "
                       "predicted cycle stays below this peak to peak (deg of load angle), by "
                       "bisection on the exact map, confirmed by a Bullet run (tolerance.csv)")
          ->check(Within(0, 3600, true));
  backlash->add_option("--set", st.overrides, "Override a key of every scene (repeatable)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : gearsim::kExitConfigError;
  }
  st.max_cycle_given = max_cycle->count() > 0;
  if (run->parsed()) return RunCommand(scene, out_dir, overrides, quiet, pictures, plot);
  if (plot_command->parsed()) {
    if (plot_dirs.size() > 1 && plot_out.empty()) {
      std::cerr << "error: plot: give --out DIR for several run folders\n";
      return gearsim::kExitConfigError;
    }
    return PlotCommand(plot_dirs, plot_out, plot_time);
  }
  if (batch->parsed()) return BatchCommand(b);
  if (merge->parsed()) return MergeCommand(merge_dirs, merge_out);
  if (backlash->parsed()) {
    std::string command_line = "gearsim";
    for (int i = 1; i < argc; ++i) command_line += fmt::format(" {}", argv[i]);
    return StudyCommand(st, command_line);
  }
  if (analyze->parsed()) return AnalyzeCommand(scene, overrides, json, bode);
  if (tune.command->parsed()) return gearsim::cli::TuneCommand(tune);
  for (DesignOptions* o : {&pid_design, &place_design, &integral_design}) {
    if (o->command->parsed()) {
      return DesignCommand(o->scene, o->overrides, Completed(*o), o->write_scene, o->verify);
    }
  }
  return 0;
}
