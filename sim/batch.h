#pragma once
// `gearsim batch`: every point of a sweep, in parallel worker processes (one Bullet world each,
// and a crash in one cannot take the batch down), resumable, with a deterministic summary.

#include <filesystem>
#include <functional>
#include <string>

#include "sim/sweep.h"

namespace gearsim::sim {

struct BatchOptions {
  std::filesystem::path out;
  int jobs = 1;
  /// Progress after each finished point: (done, total). The CLI draws a bar or plain lines.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct BatchCounts {
  std::size_t total = 0, skipped = 0, ok = 0, spec_failed = 0, diverged = 0, error = 0;
};

/// Runs the points not yet finished in OUT/runs/ (each point's result is OUT/runs/<hash>.json,
/// keyed by the hash of its resolved scenario and written atomically), then writes
/// OUT/summary.csv (one row per point in sweep order: index, parameters, status, reason, every
/// metric; byte-identical for any job count) and OUT/manifest.json.
BatchCounts RunBatch(const Sweep& sweep, const BatchOptions& options);

}  // namespace gearsim::sim
