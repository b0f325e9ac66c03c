#include "sim/core/errors.h"

#include <fmt/format.h>

namespace gearsim {

ConfigError::ConfigError(const std::string& location, const std::string& key,
                         const std::string& problem)
    : std::runtime_error(fmt::format("{}: {}: {}", location, key, problem)),
      location_(location),
      key_(key),
      problem_(problem) {}

SimulationError::SimulationError(double time_s, const std::string& signal,
                                 const std::string& problem)
    : std::runtime_error(fmt::format("t = {:.6f} s: {}: {}", time_s, signal, problem)),
      time_s_(time_s),
      signal_(signal),
      problem_(problem) {}

void DemandFailed(const char* condition, const char* file, int line) {
  throw InternalError(fmt::format("{}:{}: GEARSIM_DEMAND({}) failed", file, line, condition));
}

}  // namespace gearsim
