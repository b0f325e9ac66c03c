#pragma once
// The three kinds of failure: bad user input, a numerical failure in a run, and a broken
// invariant of our own (a bug). The command line gives each its own exit code (sim/cli/main.cc).

#include <cstddef>
#include <stdexcept>
#include <string>

namespace gearsim {

/// Bad input: a scenario file, a --set override or a command-line value. The message always
/// starts with the location, e.g. "scenes/x.yaml:14:7: plant.gears.load.teeth: must be > 0, got
/// -3".
class ConfigError : public std::runtime_error {
 public:
  /// `location` is "file:line:col" (or "--set key=value"), `key` the dotted path of the entry.
  ConfigError(const std::string& location, const std::string& key, const std::string& problem);
  const std::string& location() const { return location_; }
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string location_, key_, problem_;
};

/// A run that failed numerically (NaN, Inf, a state out of the model's validity).
class SimulationError : public std::runtime_error {
 public:
  SimulationError(double time_s, const std::string& signal, const std::string& problem);
  double time_s() const { return time_s_; }
  const std::string& signal() const { return signal_; }
  const std::string& problem() const { return problem_; }

 private:
  double time_s_;
  std::string signal_, problem_;
};

/// Work of many points that stopped before each had a result: `done` of `total` have theirs (kept
/// on disk) and the same command resumes with the rest. `interrupted`: by Ctrl-C (SIGINT); else
/// results that could not be written (a full disk).
class UnfinishedError : public std::runtime_error {
 public:
  UnfinishedError(const std::string& message, std::size_t done, std::size_t total, bool interrupted)
      : std::runtime_error(message), done_(done), total_(total), interrupted_(interrupted) {}
  std::size_t done() const { return done_; }
  std::size_t total() const { return total_; }
  bool interrupted() const { return interrupted_; }

 private:
  std::size_t done_, total_;
  bool interrupted_;
};

/// One of our own invariants broke: a bug in gearsim, never the user's input. Thrown (not an
/// abort) so that the command line can say it is a bug with its own exit code and a batch can
/// record the one point as failed and go on.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Throws InternalError("file:line: GEARSIM_DEMAND(condition) failed").
[[noreturn]] void DemandFailed(const char* condition, const char* file, int line);

}  // namespace gearsim

/// Throws InternalError with file:line when one of our own invariants is broken. Never for user
/// input.
#define GEARSIM_DEMAND(condition) \
  ((condition) ? static_cast<void>(0) : ::gearsim::DemandFailed(#condition, __FILE__, __LINE__))
