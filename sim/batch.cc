#include "sim/batch.h"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/core/errors.h"
#include "sim/run.h"
#include "sim/scenario_loader.h"

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;

// The columns every row has, in this order, after index and the parameters.
const char* const kMetrics[] = {
    "rise_time_s", "settling_time_s",     "overshoot_pct",     "steady_state_error", "iae", "ise",
    "itae",        "control_energy_V2_s", "saturation_time_s", "peak_current_A"};

std::string Text(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_number()) return fmt::format("{}", v.get<double>());
  return v.get<std::string>();
}

// What one point gives: its status and metrics, as the row of the summary will show them.
nlohmann::json RunPoint(const Sweep& sweep, const SweepPoint& point) {
  nlohmann::json r;
  r["index"] = point.index;
  const auto start = std::chrono::steady_clock::now();
  try {
    const ScenarioConfig config = LoadScenario(sweep.base_scene, point.overrides);
    const RunResult result = RunScenario(config);
    const nlohmann::json m = MetricsJson(config, result);
    for (const char* key : kMetrics) {
      if (m.contains(key)) r["metrics"][key] = m[key];
    }
    r["metrics"]["steady_state_error"] = result.metrics.steady_state_error;
    r["status"] = result.metrics.passed ? "ok" : "spec_failed";
    std::string failed;
    for (const SpecCheck& c : result.metrics.checks) {
      if (!c.passed) failed += fmt::format("{}{}", failed.empty() ? "" : "; ", c.name);
    }
    r["reason"] = failed;
  } catch (const SimulationError& e) {
    r["status"] = "diverged";
    r["reason"] = e.what();
  } catch (const std::exception& e) {
    r["status"] = "error";
    r["reason"] = e.what();
  }
  r["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

// The file a point's result lives in: keyed by its resolved scenario, so a changed base scene
// or axis value is a new point, and a rerun finds what is done.
std::string KeyOf(const Sweep& sweep, const SweepPoint& point) {
  try {
    return InputHash(LoadScenario(sweep.base_scene, point.overrides));
  } catch (const std::exception&) {
    std::uint64_t hash = 1469598103934665603ull;  // an unloadable point: hash its overrides
    std::string text = sweep.base_scene;
    for (const auto& o : point.overrides) text += fmt::format("\n{}", o);
    for (const unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
    return fmt::format("{:016x}", hash);
  }
}

std::string Now() {
  const std::time_t t = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return text;
}

}  // namespace

BatchCounts RunBatch(const Sweep& sweep, const BatchOptions& options) {
  const fs::path runs = options.out / "runs";
  fs::create_directories(runs);
  const std::string started = Now();
  BatchCounts counts;
  counts.total = sweep.points.size();
  std::vector<std::string> keys;
  std::vector<std::size_t> todo;
  for (const SweepPoint& p : sweep.points) {
    keys.push_back(KeyOf(sweep, p));
    if (fs::exists(runs / (keys.back() + ".json"))) {
      ++counts.skipped;
    } else {
      todo.push_back(p.index);
    }
  }
  // Worker processes, at most `jobs` at a time; each writes its own result file and exits.
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = counts.skipped;
  auto reap = [&] {
    int status = 0;
    const pid_t pid = wait(&status);
    if (pid <= 0) return;
    const std::size_t index = running.at(pid);
    running.erase(pid);
    const fs::path file = runs / (keys[index] + ".json");
    if (!fs::exists(file)) {  // the worker died without a word: record why
      nlohmann::json r;
      r["index"] = index;
      r["status"] = "error";
      r["reason"] = WIFSIGNALED(status)
                        ? fmt::format("the run crashed (signal {})", WTERMSIG(status))
                        : fmt::format("the run exited with {}", WEXITSTATUS(status));
      WriteFileAtomically(file, r.dump() + "\n");
    }
    ++done;
    if (options.progress) options.progress(done, counts.total);
  };
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < std::max(1, options.jobs)) {
      const std::size_t index = todo[next++];
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("fork failed");
      if (pid == 0) {
        int code = 0;
        try {
          WriteFileAtomically(runs / (keys[index] + ".json"),
                              RunPoint(sweep, sweep.points[index]).dump() + "\n");
        } catch (...) {
          code = 1;
        }
        std::fflush(nullptr);
        _exit(code);
      }
      running[pid] = index;
    }
    reap();
  }
  // The summary, in sweep order, from the result files alone: the same for any job count and
  // for an interrupted and resumed batch.
  std::string csv = "index";
  for (const auto& k : sweep.keys) csv += fmt::format(",{}", k);
  csv += ",status,reason";
  for (const char* m : kMetrics) csv += fmt::format(",{}", m);
  csv += "\n";
  nlohmann::json timings = nlohmann::json::array();
  for (const SweepPoint& p : sweep.points) {
    std::ifstream in(runs / (keys[p.index] + ".json"));
    const nlohmann::json r = nlohmann::json::parse(in);
    const std::string status = r["status"];
    counts.ok += status == "ok";
    counts.spec_failed += status == "spec_failed";
    counts.diverged += status == "diverged";
    counts.error += status == "error";
    std::string row = std::to_string(p.index);
    for (const auto& [key, value] : p.values) row += fmt::format(",{}", value);
    std::string reason = r.value("reason", "");
    for (char& c : reason) {
      if (c == ',' || c == '\n' || c == '"') c = ';';
    }
    row += fmt::format(",{},{}", status, reason);
    for (const char* m : kMetrics) {
      row += fmt::format(
          ",{}", r.contains("metrics") && r["metrics"].contains(m) ? Text(r["metrics"][m]) : "");
    }
    csv += fmt::format("{}\n", row);
    timings.push_back({{"index", p.index}, {"wall_s", r.value("wall_s", 0.0)}});
  }
  WriteFileAtomically(options.out / "summary.csv", csv);
  nlohmann::json manifest;
  manifest["sweep"] = sweep.file;
  manifest["base_scene"] = sweep.base_scene;
  manifest["gearsim_version"] = Version();
  manifest["points"] = nlohmann::json::array();
  for (const SweepPoint& p : sweep.points) {
    manifest["points"].push_back(
        {{"index", p.index}, {"overrides", p.overrides}, {"key", keys[p.index]}});
  }
  manifest["started"] = started;
  manifest["finished"] = Now();
  manifest["jobs"] = options.jobs;
  manifest["wall_s_per_point"] = timings;
  WriteFileAtomically(options.out / "manifest.json", manifest.dump(2) + "\n");
  return counts;
}

}  // namespace gearsim::sim
