#pragma once
// The commands of the gearsim command line, one file each (run_command.cc, plot_command.cc, ...).
// Each adds itself to the app over its request struct, the one home of its defaults (the
// library's options struct where the library has one), and returns what runs it once parsed.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace gearsim::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  // the exit code (sim/core/exit_codes.h)
};

Command AddRunCommand(CLI::App& app);
Command AddPlotCommand(CLI::App& app);
Command AddAnalyzeCommand(CLI::App& app);
Command AddKeysCommand(CLI::App& app);
/// design pid, place and integral (design_command.cc).
std::vector<Command> AddDesignCommands(CLI::App& design);
/// design tune (tune_command.cc).
Command AddTuneCommand(CLI::App& design);
Command AddBatchCommand(CLI::App& app);
Command AddMergeCommand(CLI::App& app);
/// study backlash; `command_line` is what the report quotes.
Command AddBacklashStudyCommand(CLI::App& study, const std::string& command_line);

}  // namespace gearsim::cli
