// The gearsim command line: the app, its commands (one file each, commands.h), and the one that
// was parsed run.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <string>
#include <vector>

#include "sim/cli/commands.h"
#include "sim/core/exit_codes.h"
#include "sim/core/version.h"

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
      "  gearsim design pid --damping 0.7 --phase-margin 65 --retune 9,10,4.5 --verify",
      "gearsim"};  // the name in "Usage:", whatever path ran it
  app.set_version_flag("--version", gearsim::Version());
  app.footer(gearsim::kExitCodesHelp);
  app.require_subcommand(1);

  using namespace gearsim::cli;
  std::vector<Command> commands = {AddRunCommand(app), AddPlotCommand(app), AddAnalyzeCommand(app)};
  CLI::App* design = app.add_subcommand(
      "design",
      "Design a controller from specs on a scene's linear model, print every step, write a ready "
      "scene (--write-scene) and run it (--verify).");
  design->require_subcommand(1);
  for (Command& c : AddDesignCommands(*design)) commands.push_back(std::move(c));
  commands.push_back(AddTuneCommand(*design));
  commands.push_back(AddBatchCommand(app));
  commands.push_back(AddMergeCommand(app));
  CLI::App* study = app.add_subcommand("study", "Sensitivity studies over many runs");
  study->require_subcommand(1);
  std::string command_line = "gearsim";
  for (int i = 1; i < argc; ++i) command_line += fmt::format(" {}", argv[i]);
  commands.push_back(AddBacklashStudyCommand(*study, command_line));
  commands.push_back(AddKeysCommand(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : gearsim::kExitConfigError;
  }
  for (const Command& c : commands) {
    if (c.app->parsed()) return c.run();
  }
  return 0;
}
