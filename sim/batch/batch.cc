#include "sim/batch/batch.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "sim/batch/batch_report.h"
#include "sim/batch/folder_lock.h"
#include "sim/batch/worker_pool.h"
#include "sim/core/errors.h"
#include "sim/core/exit_codes.h"
#include "sim/core/files.h"
#include "sim/core/hash.h"
#include "sim/core/text.h"
#include "sim/core/units.h"
#include "sim/core/version.h"
#include "sim/run/run_outputs.h"
#include "sim/scenario/plant_descriptor.h"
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

// After the metrics: the play each servo mesh ran with, in deg at its driven wheel (backlash_deg
// as given, or for law teeth the play computed from the teeth), so a sweep over tolerances shows
// what they gave. Empty for the maglev.
const models::Mesh kPlayMeshes[] = {models::Mesh::kMotorLoad, models::Mesh::kLoadSensor};

std::string PlayColumn(models::Mesh mesh, const char* which = "play") {
  return fmt::format("{}.{}_deg", models::kMeshNames[static_cast<int>(mesh)], which);
}

// A teeth mesh whose wheels have errors: its play's least and largest along the revolution
// (computed from the runout and pitch deviations), two more columns each, only in a sweep that
// has them.
constexpr const char* kRangeColumns[] = {"play_min", "play_max"};

bool HasRangeColumns(const std::vector<nlohmann::json>& results) {
  for (const nlohmann::json& r : results) {
    if (!r.contains("plays")) continue;
    for (const models::Mesh mesh : kPlayMeshes)
      if (r["plays"].contains(PlayColumn(mesh, "play_min"))) return true;
  }
  return false;
}

std::string Text(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_number()) return fmt::format("{}", v.get<double>());
  return v.get<std::string>();
}

// What the parent knows of a point before it runs. The key names the file its result lives in:
// the hash of its resolved scenario, so a changed base scene or axis value is a new point, and a
// rerun finds what is done. The physics steps set its default time limit.
struct PointPlan {
  std::string key;
  double physics_steps = 0.0;
};

PointPlan PlanOf(const Sweep& sweep, const SweepPoint& point) {
  try {
    const ScenarioConfig config = LoadScenario(sweep.base_scene, point.overrides);
    return {InputHash(config), config.time.duration_s / config.time.physics_step_s};
  } catch (const std::exception&) {
    std::string text = sweep.base_scene;  // an unloadable point: hash its overrides
    for (const auto& o : point.overrides) text += fmt::format("\n{}", o);
    return {HashText(text), 0.0};
  }
}

// The sweep as written (its base scene and every point's overrides), not as resolved: a folder
// keeps its sweep when the base scene is edited.
std::string DefinitionOf(const Sweep& sweep) {
  std::string text = fs::weakly_canonical(sweep.base_scene).string();
  for (const SweepPoint& p : sweep.points) {
    text += "\n";
    for (const auto& o : p.overrides) text += o + "\t";
  }
  return HashText(text);
}

std::string Now() {
  const std::time_t t = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return text;
}

nlohmann::json ReadJson(const fs::path& file) {
  std::string text;
  try {
    text = ReadInputFile(file);
  } catch (const InputFileError& e) {
    throw std::runtime_error(fmt::format("{} {}", file.string(), e.what()));
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(
        fmt::format("{} is not a readable result ({})", file.string(), e.what()));
  }
}

// The result in `file`, or null when there is none a batch can use: absent, or cut short by a
// crash or a full disk, or not a result.
nlohmann::json ReadResult(const fs::path& file) {
  try {
    nlohmann::json r = ReadJson(file);
    if (r.is_object() && r.contains("status") && r["status"].is_string()) return r;
  } catch (const std::runtime_error&) {
  }
  return nullptr;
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
  std::vector<nlohmann::json> results;
  for (const nlohmann::json& p : manifest["points"])
    results.push_back(ReadJson(ResultFile(out, p)));
  const bool ranges = HasRangeColumns(results);
  for (const models::Mesh mesh : kPlayMeshes) {
    csv += "," + PlayColumn(mesh);
    if (ranges)
      for (const char* which : kRangeColumns) csv += "," + PlayColumn(mesh, which);
  }
  csv += "\n";
  std::size_t next = 0;
  for (const nlohmann::json& p : manifest["points"]) {
    const nlohmann::json& r = results[next++];
    const std::string status = r["status"];
    ++counts.total;
    counts.ok += status == "ok";
    counts.spec_failed += status == "spec_failed";
    counts.diverged += status == "diverged";
    counts.invalid += status == "invalid";
    counts.error += status == "error";
    std::string row = std::to_string(p["index"].get<std::size_t>());
    for (const auto& kv : p["values"]) row += fmt::format(",{}", kv[1].get<double>());
    row += fmt::format(",{},{}", status, CsvField(r.value("reason", "")));
    for (const char* m : kMetrics) {
      row += fmt::format(
          ",{}", r.contains("metrics") && r["metrics"].contains(m) ? Text(r["metrics"][m]) : "");
    }
    for (const models::Mesh mesh : kPlayMeshes) {
      std::vector<std::string> keys = {PlayColumn(mesh)};
      if (ranges)
        for (const char* which : kRangeColumns) keys.push_back(PlayColumn(mesh, which));
      for (const std::string& key : keys) {
        row += fmt::format(
            ",{}", r.contains("plays") && r["plays"].contains(key) ? Text(r["plays"][key]) : "");
      }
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
    if (const models::GearTrainParams* train = DescriptorOf(config).GearTrain(config)) {
      for (const models::Mesh mesh : kPlayMeshes) {
        r["plays"][PlayColumn(mesh)] = RadToDeg(train->mesh(mesh).backlash_rad);
        for (const ToothMeshReport& t : result.tooth_meshes) {
          if (t.mesh != mesh || !t.computed_range) continue;
          r["plays"][PlayColumn(mesh, "play_min")] = RadToDeg(t.computed_range->min_rad);
          r["plays"][PlayColumn(mesh, "play_max")] = RadToDeg(t.computed_range->max_rad);
        }
      }
      if (m.contains("tooth_meshes")) r["tooth_meshes"] = m["tooth_meshes"];
    }
    r["status"] = result.metrics.passed ? "ok" : "spec_failed";
    std::string failed;
    for (const SpecCheck& c : result.metrics.checks) {
      if (!c.passed) failed += fmt::format("{}{}", failed.empty() ? "" : "; ", c.name);
    }
    r["reason"] = failed;
    // Every spec judged, met or not: the report's yield names the specs that never failed too.
    r["specs"] = nlohmann::json::array();
    for (const SpecCheck& c : result.metrics.checks) {
      r["specs"].push_back({{"name", c.name}, {"passed", c.passed}});
    }
    if (options.extra) r["extra"] = options.extra(config, result);
    if (options.save_runs) {
      const fs::path dir = result_file.parent_path() / result_file.stem();
      fs::create_directories(dir);
      WriteRunOutputs(dir, config, result);
    }
  } catch (const SimulationError& e) {
    r["status"] = "diverged";
    r["reason"] = e.what();
  } catch (const ConfigError& e) {
    r["status"] = "invalid";
    r["reason"] = e.what();
  } catch (const std::exception& e) {  // e.g. an output that could not be written
    r.erase("metrics");  // an error row has no numbers, whatever was measured before it
    r.erase("plays");
    r.erase("tooth_meshes");
    r.erase("specs");
    r.erase("extra");
    r["status"] = "error";
    r["reason"] = e.what();
  }
  r["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  try {
    WriteFileAtomically(result_file, r.dump() + "\n");
  } catch (const std::exception& e) {
    std::cerr << fmt::format("gearsim batch: point {}: {}\n", point.index, e.what());
    throw;  // the worker ends; the parent records the point as an error if it can
  }
}

// A point is done when its result file holds a result a rerun would not change: any status but
// `error` (a crash, a timeout, a failed write: worth another try). A file cut short or absent is
// redone, and so is a run whose saved outputs are missing.
bool Finished(const fs::path& result_file, bool save_runs) {
  const nlohmann::json r = ReadResult(result_file);
  if (r.is_null()) return false;
  const std::string status = r["status"];
  if (status == "error") return false;
  if (!save_runs) return true;
  const bool ran = status == "ok" || status == "spec_failed";
  return !ran || fs::exists(result_file.parent_path() / result_file.stem() / "metrics.json");
}

// The manifest a folder holds, or null: none, or one cut short by a crash (this batch rewrites it).
nlohmann::json ReadManifest(const fs::path& out) {
  const fs::path file = out / "manifest.json";
  if (!fs::exists(file)) return nullptr;
  try {
    nlohmann::json m = ReadJson(file);
    if (m.is_object() && m.contains("definition_id") && m.contains("points")) return m;
  } catch (const std::runtime_error&) {
  }
  return nullptr;
}

std::string OverridesText(const nlohmann::json& overrides) {
  std::string text;
  for (const auto& o : overrides) text += o.get<std::string>() + "\t";
  return text;
}

// A folder holds one sweep, which may grow: a sweep on the same base scene that keeps every point
// of the folder's (by its overrides) adds points to it. Another base scene, or a sweep without some
// of the folder's points, is refused. Returns the folder's history so far (empty for a new one).
nlohmann::json RequireGrowth(const fs::path& out, const Sweep& sweep,
                             const std::string& definition) {
  const nlohmann::json old = ReadManifest(out);
  if (old.is_null()) return nlohmann::json::array();
  nlohmann::json history = old.value("history", nlohmann::json::array());
  if (old["definition_id"] == definition) return history;
  const std::string other =
      fmt::format("holds the batch of another sweep ({}, {} points)",
                  old.value("sweep", std::string("?")), old.value("total_points", 0));
  const std::string base = fs::weakly_canonical(sweep.base_scene).string();
  const std::string old_base = fs::weakly_canonical(old.value("base_scene", "")).string();
  if (old_base != base) {
    throw ConfigError(out.string(), "--out",
                      fmt::format("{} on the base scene {}, not {}; a folder grows only by points "
                                  "on its own base scene: give another --out, or remove the "
                                  "folder to start over",
                                  other, old_base, base));
  }
  std::set<std::string> kept;
  for (const SweepPoint& p : sweep.points) kept.insert(OverridesText(nlohmann::json(p.overrides)));
  std::size_t dropped = 0;
  std::string first;
  for (const nlohmann::json& p : old["points"]) {
    if (kept.count(OverridesText(p["overrides"]))) continue;
    if (dropped++ == 0) first = OverridesText(p["overrides"]);
  }
  if (dropped == 0) return history;
  if (!first.empty()) first.pop_back();
  std::replace(first.begin(), first.end(), '\t', ' ');
  throw ConfigError(out.string(), "--out",
                    fmt::format("{}: {} of its points are not in this sweep (the first: {}); a "
                                "sweep may add points to a folder, not drop them: give another "
                                "--out, or remove the folder to start over",
                                other, dropped, first.empty() ? "the base scene alone" : first));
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

double PointTimeout(const BatchOptions& options, const PointPlan& plan) {
  if (options.point_timeout_s > 0.0) return options.point_timeout_s;
  return kPointTimeoutBase_s + kPointTimeoutPerStep_s * plan.physics_steps;
}

int DefaultJobs() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

namespace {

// The manifest as the batch starts: the sweep, its identity (every point's key, so every shard
// computes the same), this shard's points, the build; `finished` is filled in at the end.
nlohmann::json StartManifest(const Sweep& sweep, const BatchOptions& options,
                             const std::vector<PointPlan>& plans, const std::string& definition,
                             const std::string& started) {
  std::string all_keys;
  nlohmann::json points = nlohmann::json::array();
  for (const SweepPoint& p : sweep.points) {
    all_keys += plans[p.index].key + "\n";
    if (!options.shard.Owns(p.index)) continue;
    nlohmann::json values = nlohmann::json::array();
    for (const auto& [key, value] : p.values) values.push_back({key, value});
    points.push_back({{"index", p.index},
                      {"values", values},
                      {"overrides", p.overrides},
                      {"key", plans[p.index].key}});
  }
  nlohmann::json manifest;
  manifest["sweep"] = sweep.file;
  manifest["name"] = sweep.name;
  manifest["base_scene"] = sweep.base_scene;
  manifest["sweep_id"] = HashText(all_keys);
  manifest["definition_id"] = definition;
  manifest["total_points"] = sweep.points.size();
  manifest["shard"] = {{"index", options.shard.index}, {"count", options.shard.count}};
  manifest["gearsim_version"] = Version();
  const BuildInfo build = ThisBuild();
  manifest["build"] = {{"build_type", build.build_type},
                       {"compiler", build.compiler},
                       {"cxx_flags", build.cxx_flags},
                       {"sanitize", build.sanitize}};
  manifest["axes"] = sweep.keys;
  manifest["colour_by"] = options.colour_by;
  manifest["points"] = points;
  manifest["started"] = started;
  manifest["finished"] = nullptr;
  manifest["jobs"] = options.jobs;
  return manifest;
}

// Runs `todo` in worker processes, at most `jobs`; each writes one result file per point it
// runs. A result the parent cannot write (a full disk) is said once the pool is down.
std::string RunPoints(const Sweep& sweep, const BatchOptions& options,
                      const std::vector<PointPlan>& plans, const std::vector<std::size_t>& todo,
                      const BatchCounts& counts) {
  const fs::path runs = options.out / "runs";
  std::size_t done = counts.skipped;
  std::string write_failure;
  if (options.progress) options.progress({done, counts.total, counts.skipped});
  try {
    RunInWorkers(
        todo, options.jobs,
        [&](std::size_t index) {
          RunWorker(sweep, sweep.points[index], options, runs / (plans[index].key + ".json"));
        },
        [&](std::size_t index, const std::string& failure) {
          const fs::path file = runs / (plans[index].key + ".json");
          // The worker died without a word (or without managing to write it).
          if (!failure.empty() && ReadResult(file).is_null()) {
            nlohmann::json r;
            r["index"] = index;
            r["status"] = "error";
            r["reason"] = failure;
            try {
              WriteFileAtomically(file, r.dump() + "\n");
            } catch (const std::runtime_error& e) {
              if (write_failure.empty()) write_failure = e.what();
            }
          }
          ++done;
          if (options.progress) options.progress({done, counts.total, counts.skipped});
        },
        [&](std::size_t index) { return PointTimeout(options, plans[index]); });
  } catch (const UnfinishedError& e) {
    throw UnfinishedError(
        fmt::format("{} of {} points done (their results are kept in {}); the same command "
                    "resumes with the other {}",
                    done, counts.total, runs.string(), counts.total - done),
        done, counts.total, e.interrupted());
  }
  return write_failure;
}

// Every point of the shard must have its result; those that do not are named, and the same
// command runs only them.
void RequireEveryResult(const fs::path& out, const nlohmann::json& points,
                        const std::string& write_failure) {
  std::string unfinished;
  std::size_t missing = 0;
  for (const nlohmann::json& p : points) {
    if (!ReadResult(ResultFile(out, p)).is_null()) continue;
    if (++missing <= 5) unfinished += fmt::format(" {}", ResultFile(out, p).string());
  }
  if (missing == 0) return;
  throw UnfinishedError(
      fmt::format("{}{} of {} points have no result ({}{}); free the space and rerun the same "
                  "command: it runs only those",
                  write_failure.empty() ? "" : write_failure + "; ", missing, points.size(),
                  unfinished.substr(1), missing > 5 ? " ..." : ""),
      points.size() - missing, points.size(), false);
}

}  // namespace

BatchCounts RunBatch(const Sweep& sweep, const BatchOptions& options) {
  if (!options.colour_by.empty() &&
      std::find(sweep.keys.begin(), sweep.keys.end(), options.colour_by) == sweep.keys.end()) {
    std::string keys;
    for (const std::string& k : sweep.keys) keys += (keys.empty() ? "" : ", ") + k;
    throw ConfigError("--colour-by " + options.colour_by, "colour_by",
                      fmt::format("expected one of the sweep's axes: {}", keys));
  }
  const FolderLock lock(options.out);
  const std::string definition = DefinitionOf(sweep);
  nlohmann::json history = RequireGrowth(options.out, sweep, definition);
  fs::create_directories(options.out / "runs");
  const std::string started = Now();
  std::vector<PointPlan> plans;
  for (const SweepPoint& p : sweep.points) plans.push_back(PlanOf(sweep, p));
  nlohmann::json manifest = StartManifest(sweep, options, plans, definition, started);

  const nlohmann::json points = manifest["points"];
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
  // Every batch run on the folder, oldest first: which sweep, its points, how many found done.
  history.push_back({{"started", started},
                     {"finished", nullptr},
                     {"sweep", sweep.file},
                     {"definition_id", definition},
                     {"points", counts.total},
                     {"found_done", counts.skipped}});
  manifest["history"] = history;
  // Claimed before any point runs: an interrupted folder is still this sweep's.
  WriteFileAtomically(options.out / "manifest.json", manifest.dump(2) + "\n");
  const std::string write_failure = RunPoints(sweep, options, plans, todo, counts);
  RequireEveryResult(options.out, points, write_failure);
  manifest["finished"] = Now();
  manifest["history"].back()["finished"] = manifest["finished"];
  nlohmann::json timings = nlohmann::json::array();
  for (const nlohmann::json& p : points) {
    timings.push_back({{"index", p["index"]},
                       {"wall_s", ReadJson(ResultFile(options.out, p)).value("wall_s", 0.0)}});
  }
  manifest["wall_s_per_point"] = timings;
  const BatchCounts written = WriteSummary(options.out, manifest);
  if (options.report) WriteBatchReport(options.out, manifest);
  WriteFileAtomically(options.out / "manifest.json", manifest.dump(2) + "\n");
  counts.ok = written.ok;
  counts.spec_failed = written.spec_failed;
  counts.diverged = written.diverged;
  counts.invalid = written.invalid;
  counts.error = written.error;
  return counts;
}

int ExitCodeOf(const BatchCounts& c) {
  int code = kExitDone;
  for (const auto& [count, status] : {std::pair{c.spec_failed, "spec_failed"},
                                      {c.invalid, "invalid"},
                                      {c.diverged, "diverged"},
                                      {c.error, "error"}}) {
    if (count > 0) code = WorseExitCode(code, ExitCodeOfStatus(status));
  }
  return code;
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
      if (!ReadResult(ResultFile(dir, p)).is_null()) points.try_emplace(p["index"], p, dir);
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
  const FolderLock lock(out);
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
  WriteBatchReport(out, merged);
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
