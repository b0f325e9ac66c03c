#include "sim/cli/exit_codes.h"

#include <gtest/gtest.h>

#include <new>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sim/core/errors.h"

namespace gearsim::cli {
namespace {

// The guard's code and message for what a subcommand throws.
struct Outcome {
  int code;
  std::string message;
};

Outcome Guard(const std::function<int()>& command) {
  std::ostringstream err;
  const int code = RunGuarded(command, err);
  return {code, err.str()};
}

constexpr const char* kBugNote =
    "\nThis is a bug in gearsim, not a problem with your input: please report it with the "
    "command line that caused it.\n";

TEST(ExitCodes, UserErrorsAre2AndDivergenceIs3) {
  const Outcome config = Guard([]() -> int {
    throw ConfigError("scenes/x.yaml:3:5", "controller.kp", "expected a number");
  });
  EXPECT_EQ(config.code, 2);
  EXPECT_EQ(config.message, "error: scenes/x.yaml:3:5: controller.kp: expected a number\n");
  const Outcome output = Guard([]() -> int { throw std::runtime_error("cannot write out/x"); });
  EXPECT_EQ(output.code, 2);
  EXPECT_EQ(output.message, "error: cannot write out/x\n");
  const Outcome diverged =
      Guard([]() -> int { throw SimulationError(1.5, "ball.gap_m", "not finite"); });
  EXPECT_EQ(diverged.code, 3);
  EXPECT_EQ(diverged.message, "simulation failed: t = 1.500000 s: ball.gap_m: not finite\n");
  EXPECT_EQ(Guard([] { return 1; }).code, 1);
  EXPECT_EQ(Guard([] { return 0; }).message, "");
}

// A failed invariant is a bug of ours, not "bad scenario": code 4 and a message that says so,
// naming the C++ file and line of the check.
TEST(ExitCodes, InternalFailuresAre4AndSayItIsABug) {
  const int line = __LINE__ + 2;  // the line of the check below
  const Outcome demand = Guard([]() -> int {
    GEARSIM_DEMAND(1 + 1 == 3);
    return 0;
  });
  EXPECT_EQ(demand.code, 4);
  EXPECT_EQ(demand.message, "internal error: " + std::string(__FILE__) + ":" +
                                std::to_string(line) + ": GEARSIM_DEMAND(1 + 1 == 3) failed" +
                                kBugNote);
  const Outcome logic = Guard([]() -> int { throw std::out_of_range("no recorded signal 'x'"); });
  EXPECT_EQ(logic.code, 4);
  EXPECT_EQ(logic.message, std::string("internal error: no recorded signal 'x'") + kBugNote);
  const Outcome memory = Guard([]() -> int { throw std::bad_alloc(); });
  EXPECT_EQ(memory.code, 4);
  EXPECT_EQ(memory.message,
            std::string("internal error: out of memory (std::bad_alloc)") + kBugNote);
  EXPECT_EQ(Guard([]() -> int { throw 42; }).code, 4);
}

}  // namespace
}  // namespace gearsim::cli
