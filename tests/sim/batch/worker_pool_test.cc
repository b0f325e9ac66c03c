#include "sim/batch/worker_pool.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "tests/support/files.h"

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;

// Workers that die mid-task (a signal, an exit) lose only that task: the parent hears why, a
// fresh worker takes the rest, and every other task runs exactly once.
TEST(WorkerPoolTest, ADeadWorkerLosesOnlyItsTask) {
  const testing::ScratchDir scratch;
  const fs::path& dir = scratch.path();
  std::vector<std::size_t> tasks;
  for (std::size_t i = 0; i < 12; ++i) tasks.push_back(i);
  std::map<std::size_t, std::string> reports;
  RunInWorkers(
      tasks, 2,
      [&](std::size_t i) {
        if (i == 3) std::raise(SIGKILL);
        if (i == 7) _exit(5);
        std::ofstream(dir / std::to_string(i), std::ios::app) << getpid() << "\n";
      },
      [&](std::size_t i, const std::string& failure) {
        EXPECT_FALSE(reports.count(i)) << i << " reported twice";
        reports[i] = failure;
      });
  ASSERT_EQ(reports.size(), tasks.size());
  EXPECT_EQ(reports[3], "the run crashed (signal 9)");
  EXPECT_EQ(reports[7], "the run's worker exited with 5");
  std::set<std::string> workers;
  for (std::size_t i : tasks) {
    if (i == 3 || i == 7) {
      EXPECT_FALSE(fs::exists(dir / std::to_string(i)));
      continue;
    }
    EXPECT_EQ(reports[i], "") << i;
    std::ifstream in(dir / std::to_string(i));
    std::string pid, more;
    ASSERT_TRUE(std::getline(in, pid)) << i;
    EXPECT_FALSE(std::getline(in, more)) << i << " ran twice";
    workers.insert(pid);
  }
  // Long-lived workers: far fewer processes than tasks (2, plus one per death).
  EXPECT_LE(workers.size(), 4u);
}

// A task that never ends is killed at its limit and reported as a timeout; the other tasks,
// with no limit, run on a fresh worker.
TEST(WorkerPoolTest, AStuckTaskTimesOut) {
  std::map<std::size_t, std::string> reports;
  RunInWorkers(
      {0, 1, 2, 3}, 2,
      [](std::size_t i) {
        if (i == 1) pause();  // stuck for good
      },
      [&](std::size_t i, const std::string& failure) { reports[i] = failure; },
      [](std::size_t i) { return i == 1 ? 0.3 : 0.0; });
  ASSERT_EQ(reports.size(), 4u);
  EXPECT_EQ(reports[1], "timeout: the run took longer than 0.3 s");
  for (std::size_t i : {0, 2, 3}) EXPECT_EQ(reports[i], "") << i;
}

// When the parent's callback throws (a result it cannot write), the exception leaves the pool
// and no worker is left behind: every child is reaped.
TEST(WorkerPoolTest, AThrowingCallbackLeavesNoWorkerBehind) {
  EXPECT_THROW(RunInWorkers(
                   {0, 1, 2, 3, 4, 5}, 2, [](std::size_t) { usleep(20000); },
                   [](std::size_t, const std::string&) { throw std::runtime_error("disk full"); }),
               std::runtime_error);
  errno = 0;
  EXPECT_EQ(waitpid(-1, nullptr, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD);
}

}  // namespace
}  // namespace gearsim::sim
