// libFuzzer target: the scenario loader with --set overrides. The input is a scene file's text,
// then optionally a NUL byte and one override per line (key=value, as after --set). A refusal is
// a ConfigError; anything else that escapes (another exception, a crash, a sanitizer report, a
// hang past -timeout) is a finding.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/core/errors.h"
#include "sim/scenario/scenario_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find('\0');
  std::vector<std::string> overrides;
  if (split != std::string::npos) {
    std::size_t start = split + 1;
    for (std::size_t end; (end = input.find('\n', start)) != std::string::npos; start = end + 1) {
      overrides.push_back(input.substr(start, end - start));
    }
    overrides.push_back(input.substr(start));
  }
  try {
    // In scenes/, so that `extends: servo_pid.yaml` of a seed finds its base.
    gearsim::sim::LoadScenarioText(input.substr(0, split), GEARSIM_SOURCE_DIR "/scenes/fuzz.yaml",
                                   overrides);
  } catch (const gearsim::ConfigError&) {
  }
  return 0;
}
