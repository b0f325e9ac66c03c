#pragma once
// How a gearsim command ends, one rule for every command and for the Python module: the code of
// the worst thing that happened. A command that runs several points (batch, merge, study) ends
// with the worst of its points' codes, each the code `run` would give that point.

#include <string_view>

namespace gearsim {

inline constexpr int kExitDone = 0;             // every run finished and met its specs
inline constexpr int kExitSpecsNotMet = 1;      // a spec failed (the results are written)
inline constexpr int kExitConfigError = 2;      // bad scenario, option or output folder
inline constexpr int kExitSimulationError = 3;  // a run diverged (NaN, a ball that flew off)
inline constexpr int kExitInternalError = 4;    // a bug in gearsim
inline constexpr int kExitUnfinished = 5;  // a point did not finish: crash, timeout, failed write
inline constexpr int kExitInterrupted = 130;  // Ctrl-C (SIGINT); the same command resumes

/// The codes for --help and the README's table of exit codes.
inline constexpr const char* kExitCodesHelp =
    "Exit codes, the worst that happened (batch, merge and study: the worst of their points): 0 "
    "done, every spec met (analyze: analysed; its spec lines are predictions); 1 a spec failed (in "
    "a run, or "
    "design tune found no controller meeting them); 2 bad scenario, option or output folder "
    "(nothing "
    "written; in a batch or study: a point's scenario refused, the rest ran); 3 a run diverged; "
    "4 an internal error (a bug in gearsim: please report it with the command line); 5 a point "
    "did not finish (it crashed, timed out or its result could not be written: the same command "
    "resumes it); 130 interrupted (the same command resumes).";

/// The code of a point of a batch by its status (ok, spec_failed, invalid, diverged, error).
inline int ExitCodeOfStatus(std::string_view status) {
  if (status == "ok") return kExitDone;
  if (status == "spec_failed") return kExitSpecsNotMet;
  if (status == "invalid") return kExitConfigError;
  if (status == "diverged") return kExitSimulationError;
  return kExitUnfinished;
}

/// The worse of two codes: unfinished, then diverged, then refused, then a failed spec.
inline int WorseExitCode(int a, int b) {
  auto rank = [](int code) {
    switch (code) {
      case kExitDone:
        return 0;
      case kExitSpecsNotMet:
        return 1;
      case kExitConfigError:
        return 2;
      case kExitSimulationError:
        return 3;
      case kExitUnfinished:
        return 4;
      default:
        return 5;  // internal error, interrupted
    }
  };
  return rank(a) >= rank(b) ? a : b;
}

}  // namespace gearsim
