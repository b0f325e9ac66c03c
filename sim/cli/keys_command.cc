// gearsim keys: the scenario's keys, their units, defaults, ranges and meanings, as the tables
// of scenes/README.md (which are made with it).

#include <algorithm>
#include <iostream>

#include "sim/cli/commands.h"
#include "sim/cli/exit_codes.h"
#include "sim/core/errors.h"
#include "sim/scenario/schema.h"

namespace gearsim::cli {
namespace {

struct KeysRequest {
  std::vector<std::string> tables;  // empty: every table
};

int Keys(const KeysRequest& r) {
  return RunGuarded(
      [&] {
        const std::vector<std::string_view> all = sim::KeyTables();
        std::vector<std::string> wanted = r.tables;
        if (wanted.empty()) wanted.assign(all.begin(), all.end());
        for (const std::string& table : wanted) {
          if (std::find(all.begin(), all.end(), table) == all.end()) {
            std::string names;
            for (std::string_view t : all) names += (names.empty() ? "" : ", ") + std::string(t);
            throw ConfigError("keys " + table, "table", "no such table; expected one of " + names);
          }
          if (r.tables.size() != 1) std::cout << "## " << table << "\n\n";
          std::cout << sim::KeyTable(table) << (r.tables.size() != 1 ? "\n" : "");
        }
        return 0;
      },
      std::cerr);
}

}  // namespace

Command AddKeysCommand(CLI::App& app) {
  auto r = std::make_shared<KeysRequest>();
  CLI::App* keys = app.add_subcommand(
      "keys",
      "Print the scenario's keys as Markdown tables: every name a key may be given by, its unit, "
      "default, range and meaning (the tables of scenes/README.md are this output).");
  keys->add_option("tables", r->tables,
                   "Only these tables: top, simulation, plant.servo, plant.maglev, reference, "
                   "disturbance, controller.pid, controller.transfer_function, "
                   "controller.state_feedback, render, metrics");
  return {keys, [r] { return Keys(*r); }};
}

}  // namespace gearsim::cli
