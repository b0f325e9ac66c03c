// gearsim merge: the folders of a sharded batch joined into the one an unsharded batch writes.

#include <iostream>

#include "sim/cli/command_support.h"
#include "sim/cli/commands.h"
#include "sim/cli/exit_codes.h"

namespace gearsim::cli {
namespace {

struct MergeRequest {
  std::vector<std::string> dirs;
  std::string out = "out/merged";
};

int Merge(const MergeRequest& r) {
  return RunGuarded(
      [&] {
        const sim::BatchCounts counts = sim::MergeBatches({r.dirs.begin(), r.dirs.end()}, r.out);
        PrintCounts(counts, r.out);
        return sim::ExitCodeOf(counts);
      },
      std::cerr);
}

}  // namespace

Command AddMergeCommand(CLI::App& app) {
  auto r = std::make_shared<MergeRequest>();
  CLI::App* merge = app.add_subcommand(
      "merge",
      "Join the folders of a sharded batch (gearsim batch --shard K/N) into one: result files, "
      "summary.csv as an unsharded batch writes it, manifest.json. Fails, writing nothing, if a "
      "point is missing or a folder is from another sweep.");
  merge->add_option("dirs", r->dirs, "Batch folders")->required()->check(CLI::ExistingDirectory);
  merge->add_option("--out", r->out, "Output folder")->capture_default_str()->check(kOutputPath);
  return {merge, [r] { return Merge(*r); }};
}

}  // namespace gearsim::cli
