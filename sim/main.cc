// The gearsim command line.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gearsim: a DC servo with a backlashed three-wheel gear train (Bullet multibody), closed\n"
      "by real controllers at every control step.\n\n"
      "Example:\n  gearsim run scenes/servo_pid.yaml --out out/servo_pid\n"
      "  gearsim run scenes/servo_pid.yaml --set plant.meshes.motor_load.backlash_deg=1"};
  app.set_version_flag("--version", gearsim::sim::Version());
  app.require_subcommand(1);

  std::string scene;
  std::string out_dir = "out";
  std::vector<std::string> overrides;
  bool quiet = false;
  CLI::App* run = app.add_subcommand(
      "run",
      "Simulate one scenario: writes DIR/timeseries.csv and DIR/metrics.json and prints the "
      "metrics.\nExit codes: 0 done, 2 bad scenario or option (nothing written), 3 the run "
      "diverged.");
  run->add_option("scene", scene, "Scenario YAML file (see scenes/README.md)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--out", out_dir, "Output folder")->capture_default_str();
  run->add_option("--set", overrides,
                  "Override a scenario key, e.g. --set controller.kp=12 (repeatable; same "
                  "validation as the file)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  run->add_flag("-q,--quiet", quiet, "Print nothing on success");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitConfigError;
  }
  if (run->parsed()) return RunCommand(scene, out_dir, overrides, quiet);
  return 0;
}
