// libFuzzer target: the sweep loader (which also loads the first point's scenario). A refusal is
// a ConfigError; anything else that escapes is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/batch/sweep.h"
#include "sim/core/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    // In scenes/lab_tables/, so that the seeds' `base: ../servo_pid.yaml` finds its scene.
    gearsim::sim::LoadSweepText(std::string(reinterpret_cast<const char*>(data), size),
                                GEARSIM_SOURCE_DIR "/scenes/lab_tables/fuzz.sweep.yaml");
  } catch (const gearsim::ConfigError&) {
  }
  return 0;
}
