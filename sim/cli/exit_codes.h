#pragma once
// How the command line ends: one exit code per kind of failure, and the guard that maps a
// subcommand's exceptions onto them with one message each.

#include <functional>
#include <ostream>

namespace gearsim::cli {

inline constexpr int kExitDone = 0;
inline constexpr int kExitSpecsNotMet = 1;  // design --verify: a spec failed; design tune: unmet
inline constexpr int kExitConfigError = 2;  // bad scenario, option or output folder
inline constexpr int kExitSimulationError = 3;  // the run diverged (NaN, a ball that flew off)
inline constexpr int kExitInternalError = 4;    // a bug in gearsim
/// The codes for --help; the README says the same.
inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 done; 1 a spec failed (design --verify, design tune); 2 bad scenario, option or "
    "output folder (nothing written); 3 the run diverged; 4 an internal error (a bug in gearsim: "
    "please report it with the command line).";

/// Runs `command` and returns its code, or the code of the exception it threw after writing one
/// message to `err`: ConfigError and other std::runtime_error (an output that cannot be written)
/// 2, SimulationError 3; InternalError (a failed GEARSIM_DEMAND), any other std::logic_error,
/// std::bad_alloc and anything else 4, with a message that says it is a bug.
int RunGuarded(const std::function<int()>& command, std::ostream& err);

}  // namespace gearsim::cli
