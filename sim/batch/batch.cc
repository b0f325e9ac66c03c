#include "sim/batch/batch.h"

#include <fmt/format.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/batch/worker_pool.h"
#include "sim/core/errors.h"
#include "sim/core/files.h"
#include "sim/core/hash.h"
#include "sim/core/version.h"
#include "sim/run/run_outputs.h"
#include "sim/scenario/scenario_loader.h"

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;

// The columns every row has, in this order, after index and the parameters.
const char* const kMetrics[] = {"rise_time_s",
                                "settling_time_s",
                                "overshoot_pct",
                                "steady_state_error_deg",
                                "steady_state_error_mm",
                                "iae",
                                "ise",
                                "itae",
                                "control_energy_V2_s",
                                "saturation_time_s",
                                "peak_current_A"};

std::string Text(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_number()) return fmt::format("{}", v.get<double>());
  return v.get<std::string>();
}

// The file a point's result lives in: keyed by its resolved scenario, so a changed base scene
// or axis value is a new point, and a rerun finds what is done.
std::string KeyOf(const Sweep& sweep, const SweepPoint& point) {
  try {
    return InputHash(LoadScenario(sweep.base_scene, point.overrides));
  } catch (const std::exception&) {
    std::string text = sweep.base_scene;  // an unloadable point: hash its overrides
    for (const auto& o : point.overrides) text += fmt::format("\n{}", o);
    return HashText(text);
  }
}

std::string Now() {
  const std::time_t t = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return text;
}

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  return nlohmann::json::parse(in);
}

fs::path ResultFile(const fs::path& out, const nlohmann::json& point) {
  return out / "runs" / (point["key"].get<std::string>() + ".json");
}

// The summary, in the manifest's point order, from the result files alone: the same for any job
// count, for an interrupted and resumed batch and for merged shards.
BatchCounts WriteSummary(const fs::path& out, const nlohmann::json& manifest) {
  BatchCounts counts;
  std::string csv = "index";
  for (const auto& k : manifest["axes"]) csv += fmt::format(",{}", k.get<std::string>());
  csv += ",status,reason";
  for (const char* m : kMetrics) csv += fmt::format(",{}", m);
  csv += "\n";
  for (const nlohmann::json& p : manifest["points"]) {
    const nlohmann::json r = ReadJson(ResultFile(out, p));
    const std::string status = r["status"];
    ++counts.total;
    counts.ok += status == "ok";
    counts.spec_failed += status == "spec_failed";
    counts.diverged += status == "diverged";
    counts.error += status == "error";
    std::string row = std::to_string(p["index"].get<std::size_t>());
    for (const auto& kv : p["values"]) row += fmt::format(",{}", kv[1].get<double>());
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
  }
  WriteFileAtomically(out / "summary.csv", csv);
  return counts;
}

// Runs one point in this (forked) process and writes its result file, and with `save_runs` its
// outputs first, so an existing result file always means a finished point.
void RunWorker(const Sweep& sweep, const SweepPoint& point, const BatchOptions& options,
               const fs::path& result_file) {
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
    r["status"] = result.metrics.passed ? "ok" : "spec_failed";
    std::string failed;
    for (const SpecCheck& c : result.metrics.checks) {
      if (!c.passed) failed += fmt::format("{}{}", failed.empty() ? "" : "; ", c.name);
    }
    r["reason"] = failed;
    if (options.extra) r["extra"] = options.extra(config, result);
    if (options.save_runs) {
      const fs::path dir = result_file.parent_path() / result_file.stem();
      fs::create_directories(dir);
      WriteRunOutputs(dir, config, result);
    }
  } catch (const SimulationError& e) {
    r["status"] = "diverged";
    r["reason"] = e.what();
  } catch (const std::exception& e) {
    r["status"] = "error";
    r["reason"] = e.what();
  }
  r["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteFileAtomically(result_file, r.dump() + "\n");
}

bool Finished(const fs::path& result_file, bool save_runs) {
  if (!fs::exists(result_file)) return false;
  if (!save_runs) return true;
  const std::string status = ReadJson(result_file).value("status", "");
  const bool ran = status == "ok" || status == "spec_failed";
  return !ran || fs::exists(result_file.parent_path() / result_file.stem() / "metrics.json");
}

}  // namespace

Shard ParseShard(const std::string& text) {
  Shard s;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || !in.eof() || s.count < 1 ||
      s.index < 1 || s.index > s.count) {
    throw ConfigError("--shard " + text, "shard", "expected K/N with 1 <= K <= N, e.g. 2/8");
  }
  return s;
}

BatchCounts RunBatch(const Sweep& sweep, const BatchOptions& options) {
  const fs::path runs = options.out / "runs";
  fs::create_directories(runs);
  const std::string started = Now();
  // Every point's key (so every shard computes the same sweep identity), this shard's points.
  std::vector<std::string> keys;
  std::string all_keys;
  nlohmann::json points = nlohmann::json::array();
  for (const SweepPoint& p : sweep.points) {
    keys.push_back(KeyOf(sweep, p));
    all_keys += keys.back() + "\n";
    if (!options.shard.Owns(p.index)) continue;
    nlohmann::json values = nlohmann::json::array();
    for (const auto& [key, value] : p.values) values.push_back({key, value});
    points.push_back(
        {{"index", p.index}, {"values", values}, {"overrides", p.overrides}, {"key", keys.back()}});
  }
  BatchCounts counts;
  std::vector<std::size_t> todo;
  for (const nlohmann::json& p : points) {
    ++counts.total;
    if (Finished(ResultFile(options.out, p), options.save_runs)) {
      ++counts.skipped;
    } else {
      todo.push_back(p["index"]);
    }
  }
  // Worker processes, at most `jobs`; each writes one result file per point it runs.
  std::size_t done = counts.skipped;
  RunInWorkers(
      todo, options.jobs,
      [&](std::size_t index) {
        RunWorker(sweep, sweep.points[index], options, runs / (keys[index] + ".json"));
      },
      [&](std::size_t index, const std::string& failure) {
        const fs::path file = runs / (keys[index] + ".json");
        if (!failure.empty() && !fs::exists(file)) {  // the worker died without a word
          nlohmann::json r;
          r["index"] = index;
          r["status"] = "error";
          r["reason"] = failure;
          WriteFileAtomically(file, r.dump() + "\n");
        }
        ++done;
        if (options.progress) options.progress(done, counts.total);
      });
  nlohmann::json manifest;
  manifest["sweep"] = sweep.file;
  manifest["name"] = sweep.name;
  manifest["base_scene"] = sweep.base_scene;
  manifest["sweep_id"] = HashText(all_keys);
  manifest["total_points"] = sweep.points.size();
  manifest["shard"] = {{"index", options.shard.index}, {"count", options.shard.count}};
  manifest["gearsim_version"] = Version();
  const BuildInfo build = ThisBuild();
  manifest["build"] = {{"build_type", build.build_type},
                       {"compiler", build.compiler},
                       {"cxx_flags", build.cxx_flags},
                       {"sanitize", build.sanitize}};
  manifest["axes"] = sweep.keys;
  manifest["points"] = points;
  manifest["started"] = started;
  manifest["finished"] = Now();
  manifest["jobs"] = options.jobs;
  nlohmann::json timings = nlohmann::json::array();
  for (const nlohmann::json& p : points) {
    timings.push_back({{"index", p["index"]},
                       {"wall_s", ReadJson(ResultFile(options.out, p)).value("wall_s", 0.0)}});
  }
  manifest["wall_s_per_point"] = timings;
  const BatchCounts written = WriteSummary(options.out, manifest);
  WriteFileAtomically(options.out / "manifest.json", manifest.dump(2) + "\n");
  counts.ok = written.ok;
  counts.spec_failed = written.spec_failed;
  counts.diverged = written.diverged;
  counts.error = written.error;
  return counts;
}

BatchCounts MergeBatches(const std::vector<fs::path>& dirs, const fs::path& out) {
  if (dirs.empty()) throw ConfigError("merge", "dirs", "expected at least one batch folder");
  nlohmann::json merged;
  std::map<std::size_t, std::pair<nlohmann::json, fs::path>> points;  // index -> point, source
  nlohmann::json sources = nlohmann::json::array(), timings = nlohmann::json::array();
  for (const fs::path& dir : dirs) {
    const fs::path file = dir / "manifest.json";
    if (!fs::exists(file)) {
      throw ConfigError(dir.string(), "manifest.json", "not a batch folder (no manifest.json)");
    }
    const nlohmann::json m = ReadJson(file);
    if (merged.is_null()) {
      merged = m;
    } else if (m["sweep_id"] != merged["sweep_id"]) {
      throw ConfigError(
          file.string(), "sweep_id",
          fmt::format("from another sweep than {} ({} vs {})",
                      (dirs.front() / "manifest.json").string(), m["sweep_id"].get<std::string>(),
                      merged["sweep_id"].get<std::string>()));
    }
    for (const nlohmann::json& p : m["points"]) {
      if (fs::exists(ResultFile(dir, p))) points.try_emplace(p["index"], p, dir);
    }
    sources.push_back({{"dir", dir.string()},
                       {"shard", m["shard"]},
                       {"started", m["started"]},
                       {"finished", m["finished"]}});
    for (const auto& t : m["wall_s_per_point"]) timings.push_back(t);
  }
  const std::size_t total = merged["total_points"];
  std::string missing;
  for (std::size_t i = 0; i < total; ++i) {
    if (!points.count(i)) missing += fmt::format("{}{}", missing.empty() ? "" : ", ", i);
  }
  if (!missing.empty()) {
    throw ConfigError(
        dirs.front().string(), "points",
        fmt::format("{} of {} points have no result in any folder given: {}",
                    std::count(missing.begin(), missing.end(), ',') + 1, total, missing));
  }
  fs::create_directories(out / "runs");
  merged["points"] = nlohmann::json::array();
  for (const auto& [index, entry] : points) {
    const auto& [point, dir] = entry;
    const fs::path from = ResultFile(dir, point), to = ResultFile(out, point);
    if (fs::absolute(from) != fs::absolute(to)) {
      fs::copy_file(from, to, fs::copy_options::overwrite_existing);
      const fs::path run_dir = from.parent_path() / from.stem();
      if (fs::exists(run_dir)) {
        fs::copy(run_dir, to.parent_path() / to.stem(),
                 fs::copy_options::recursive | fs::copy_options::overwrite_existing);
      }
    }
    merged["points"].push_back(point);
  }
  std::sort(timings.begin(), timings.end(),
            [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  merged["shard"] = {{"index", 1}, {"count", 1}};
  merged["merged_from"] = sources;
  merged["wall_s_per_point"] = timings;
  const BatchCounts counts = WriteSummary(out, merged);
  WriteFileAtomically(out / "manifest.json", merged.dump(2) + "\n");
  return counts;
}

std::vector<nlohmann::json> ReadBatchResults(const fs::path& dir) {
  std::vector<nlohmann::json> results;
  const nlohmann::json manifest = ReadJson(dir / "manifest.json");
  for (const nlohmann::json& p : manifest["points"]) {
    results.push_back(ReadJson(ResultFile(dir, p)));
  }
  return results;
}

}  // namespace gearsim::sim
