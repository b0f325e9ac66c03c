#include "sim/batch/worker_pool.h"

#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "sim/core/errors.h"
#include "sim/core/memory.h"

namespace gearsim::sim {
namespace {

using Clock = std::chrono::steady_clock;

// Set by SIGINT while a pool runs: the parent stops at its next look (poll returns at once), the
// workers, which ignore SIGINT, are killed by the pool, and what finished stays.
volatile sig_atomic_t interrupt_requested = 0;
void RequestInterrupt(int) { interrupt_requested = 1; }

struct Worker {
  pid_t pid = -1;
  int requests = -1;  // the parent's end: task indices to the worker
  std::optional<std::size_t> busy;
  Clock::time_point since;  // when it took `busy`
  double limit_s = 0.0;     // how long it may take (0: no limit)
  bool killed = false;      // by us, for running past limit_s
};

bool ReadIndex(int fd, std::uint64_t* index) {
  return read(fd, index, sizeof *index) == static_cast<ssize_t>(sizeof *index);
}

bool WriteIndex(int fd, std::uint64_t index) {
  return write(fd, &index, sizeof index) == static_cast<ssize_t>(sizeof index);
}

// The pool's processes and pipes. Destroyed with workers still listed (done threw, or fork
// failed), it kills them: nothing outlives the call but orphans of a killed parent.
struct Pool {
  int results[2] = {-1, -1};  // every worker writes the index it finished; 8-byte writes are atomic
  std::vector<Worker> workers;
  struct sigaction previous = {}, previous_interrupt = {};

  Pool() {
    if (pipe(results) != 0) throw std::runtime_error("pipe failed");
    // A worker that died has closed its end: writing to it must fail, not kill the parent.
    struct sigaction ignore = {};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ignore, &previous);
    // Ctrl-C: noted, not fatal (no SA_RESTART: a poll under way returns at once).
    interrupt_requested = 0;
    struct sigaction note = {};
    note.sa_handler = RequestInterrupt;
    sigemptyset(&note.sa_mask);
    sigaction(SIGINT, &note, &previous_interrupt);
  }
  ~Pool() {
    for (const Worker& w : workers) kill(w.pid, SIGKILL);
    for (const Worker& w : workers) {
      close(w.requests);
      waitpid(w.pid, nullptr, 0);
    }
    close(results[0]);
    close(results[1]);
    sigaction(SIGPIPE, &previous, nullptr);
    sigaction(SIGINT, &previous_interrupt, nullptr);
  }

  void Spawn(const std::function<void(std::size_t)>& task) {
    int requests[2];
    if (pipe(requests) != 0) throw std::runtime_error("pipe failed");
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid < 0) {
      close(requests[0]);
      close(requests[1]);
      throw std::runtime_error("fork failed");
    }
    if (pid == 0) {
      // The terminal's Ctrl-C reaches the whole process group: the parent alone decides.
      signal(SIGINT, SIG_IGN);
      close(requests[1]);
      close(results[0]);
      for (const Worker& w : workers) close(w.requests);  // or they would never see EOF
      KeepLargeAllocationsOnTheHeap();
      std::uint64_t index = 0;
      int code = 0;
      try {
        while (ReadIndex(requests[0], &index)) {
          task(index);
          std::fflush(nullptr);
          if (!WriteIndex(results[1], index)) break;
        }
      } catch (...) {
        code = 1;
      }
      std::fflush(nullptr);
      _exit(code);
    }
    close(requests[0]);
    workers.push_back({pid, requests[1], std::nullopt, {}, 0.0, false});
  }
};

std::string WhyItDied(const Worker& w, int status) {
  if (w.killed) return fmt::format("timeout: the run took longer than {:g} s", w.limit_s);
  if (WIFSIGNALED(status)) return fmt::format("the run crashed (signal {})", WTERMSIG(status));
  return fmt::format("the run's worker exited with {}", WEXITSTATUS(status));
}

}  // namespace

void RunInWorkers(const std::vector<std::size_t>& tasks, int jobs,
                  const std::function<void(std::size_t)>& task,
                  const std::function<void(std::size_t, const std::string&)>& done,
                  const std::function<double(std::size_t)>& timeout_s) {
  if (tasks.empty()) return;
  Pool pool;
  std::vector<Worker>& workers = pool.workers;
  const std::size_t count = std::min<std::size_t>(tasks.size(), std::max(1, jobs));
  for (std::size_t i = 0; i < count; ++i) pool.Spawn(task);

  std::size_t next = 0, finished = 0;
  auto finish = [&](std::uint64_t index) {
    for (Worker& w : workers) {
      if (w.busy == index) w.busy.reset();
    }
    ++finished;
    done(index, "");
  };
  auto stop_if_interrupted = [&] {
    if (!interrupt_requested) return;
    // ~Pool kills and reaps the workers; the tasks they had are simply not done.
    throw UnfinishedError("interrupted", finished, tasks.size(), true);
  };
  while (finished < tasks.size()) {
    stop_if_interrupted();
    for (Worker& w : workers) {
      if (!w.busy && next < tasks.size()) {
        w.busy = tasks[next++];
        w.since = Clock::now();
        w.limit_s = timeout_s ? timeout_s(*w.busy) : 0.0;
        WriteIndex(w.requests, *w.busy);  // a dead worker is found by waitpid below
      }
    }
    // Every result already sent, then the deaths: a worker's last result is never taken for
    // a lost task.
    pollfd ready = {pool.results[0], POLLIN, 0};
    for (int wait_ms = 100; poll(&ready, 1, wait_ms) > 0; wait_ms = 0) {
      std::uint64_t index = 0;
      if (ReadIndex(pool.results[0], &index)) finish(index);
    }
    stop_if_interrupted();
    // A worker past its task's limit is killed; waitpid then reports it like any death.
    const Clock::time_point now = Clock::now();
    for (Worker& w : workers) {
      if (w.busy && !w.killed && w.limit_s > 0.0 &&
          std::chrono::duration<double>(now - w.since).count() > w.limit_s) {
        kill(w.pid, SIGKILL);
        w.killed = true;
      }
    }
    int status = 0;
    for (pid_t pid; (pid = waitpid(-1, &status, WNOHANG)) > 0;) {
      for (std::size_t i = 0; i < workers.size(); ++i) {
        if (workers[i].pid != pid) continue;
        const Worker dead = workers[i];
        close(dead.requests);
        workers.erase(workers.begin() + static_cast<long>(i));
        if (next < tasks.size() && workers.size() < count) pool.Spawn(task);
        if (dead.busy) {
          ++finished;
          done(*dead.busy, WhyItDied(dead, status));
        }
        break;
      }
    }
  }
  // EOF: the workers exit.
  for (const Worker& w : workers) close(w.requests);
  for (const Worker& w : workers) waitpid(w.pid, nullptr, 0);
  workers.clear();
}

}  // namespace gearsim::sim
