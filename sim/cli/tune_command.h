#pragma once
// `gearsim design tune`: its options and what it does with them.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "sim/design/tuner.h"

namespace gearsim::cli {

struct TuneOptions {
  std::string scene = "scenes/maglev_cascade.yaml";
  std::vector<std::string> overrides;
  sim::TuneRequest request;
  std::string write_scene, out;
  bool verify = false;
  double play_deg = 1.0;
  std::string objective = "least-energy";
  CLI::App* command = nullptr;
};

/// Adds `tune` under `design`.
void AddTuneCommand(CLI::App* design, TuneOptions& options);

/// Tunes, prints the report (progress on stderr), writes the scene and the trade-off, verifies.
/// Exit 0 when every spec is met (and, with --verify, holds in the Bullet runs), 1 when not.
int TuneCommand(const TuneOptions& options);

}  // namespace gearsim::cli
