#pragma once
// Long-lived forked workers for batches: each takes one task after another, so its heap and
// caches stay warm from the previous run (a fresh process per run paid ~25 % in page faults), and
// a crash still takes down only the run in flight.

#include <functional>
#include <string>
#include <vector>

namespace gearsim::sim {

/// Runs task(i) for every i of `tasks` in up to `jobs` forked worker processes, handing each
/// worker the next index when it is free. In the parent, done(i, failure) is called as each
/// finishes, in completion order: failure is empty, or why the worker died in the middle of task
/// i (a signal, an exit, or "timeout: ..." when it ran longer than timeout_s(i) seconds and was
/// killed; 0 means no limit); a fresh worker then takes over the remaining tasks. task must not
/// throw (an escaped exception ends its worker, reported as a failure). If done throws, the
/// workers are killed and reaped before the exception leaves. SIGINT (Ctrl-C) while it runs
/// kills the workers (which ignore it themselves) and throws UnfinishedError (interrupted) with
/// the count of tasks done; the previous SIGINT handler is back when it returns or throws.
void RunInWorkers(const std::vector<std::size_t>& tasks, int jobs,
                  const std::function<void(std::size_t)>& task,
                  const std::function<void(std::size_t, const std::string&)>& done,
                  const std::function<double(std::size_t)>& timeout_s = {});

}  // namespace gearsim::sim
