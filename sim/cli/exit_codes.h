#pragma once
// The guard that maps a subcommand's exceptions onto the exit codes (sim/core/exit_codes.h) with
// one message each.

#include <functional>
#include <ostream>

#include "sim/core/exit_codes.h"

namespace gearsim::cli {

/// Runs `command` and returns its code, or the code of the exception it threw after writing one
/// message to `err`: ConfigError and other std::runtime_error (an output that cannot be written)
/// 2, SimulationError 3, UnfinishedError 5 (or 130 when interrupted); InternalError (a failed
/// GEARSIM_DEMAND), any other std::logic_error, std::bad_alloc and anything else 4, with a message
/// that says it is a bug.
int RunGuarded(const std::function<int()>& command, std::ostream& err);

}  // namespace gearsim::cli
