// The gearsim command line.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "sim/analysis.h"
#include "sim/core/errors.h"
#include "sim/run.h"
#include "sim/scenario_loader.h"

namespace {

constexpr int kExitConfigError = 2;
constexpr int kExitSimulationError = 3;

int RunCommand(const std::string& scene, const std::string& out_dir,
               const std::vector<std::string>& overrides, bool quiet) {
  using namespace gearsim;
  try {
    const sim::ScenarioConfig config = sim::LoadScenario(scene, overrides);
    const sim::RunResult result = sim::RunScenario(config);
    sim::WriteRunOutputs(out_dir, config, result);
    if (!quiet) {
      std::cout << sim::Summary(config, result);
      std::cout << fmt::format("wrote      {}/timeseries.csv, {}/metrics.json\n", out_dir, out_dir);
    }
    return 0;
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitConfigError;
  } catch (const SimulationError& e) {
    std::cerr << "simulation failed: " << e.what() << "\n";
    return kExitSimulationError;
  }
}

int AnalyzeCommand(const std::string& scene, const std::vector<std::string>& overrides, bool json) {
  using namespace gearsim;
  try {
    const sim::ScenarioConfig config = sim::LoadScenario(scene, overrides);
    const nlohmann::json analysis = sim::AnalyzeScenario(config);
    std::cout << (json ? analysis.dump(2) + "\n" : sim::AnalysisReport(analysis));
    return 0;
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitConfigError;
  }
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
  CLI::App app{
      "gearsim: a DC servo with a backlashed three-wheel gear train and a magnetically levitated\n"
      "ball, simulated in Bullet and closed by real controllers at every control step.\n\n"
      "Example:\n  gearsim run scenes/servo_pid.yaml --out out/servo_pid\n"
      "  gearsim run scenes/servo_pid.yaml --set plant.meshes.motor_load.backlash_deg=1\n"
      "  gearsim analyze scenes/maglev_cascade.yaml"};
  app.set_version_flag("--version", gearsim::sim::Version());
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
      "metrics.\nExit codes: 0 done, 2 bad scenario or option (nothing written), 3 the run "
      "diverged.");
  AddSceneOptions(run, scene, overrides);
  run->add_option("--out", out_dir, "Output folder")->capture_default_str();
  run->add_flag("-q,--quiet", quiet, "Print nothing on success");

  CLI::App* analyze = app.add_subcommand(
      "analyze",
      "The linear model of a scenario: plant, open-loop poles, reachability and observability, "
      "the loop with its controller (margins at every crossing, closed-loop poles, Nyquist count, "
      "stable gain bands); for the maglev also velocity feedback and the cascade's specs.");
  AddSceneOptions(analyze, scene, overrides);
  analyze->add_flag("--json", json, "Print the analysis as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitConfigError;
  }
  if (run->parsed()) return RunCommand(scene, out_dir, overrides, quiet);
  if (analyze->parsed()) return AnalyzeCommand(scene, overrides, json);
  return 0;
}
