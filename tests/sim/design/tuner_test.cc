#include "sim/design/tuner.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "sim/analysis/loop_response.h"
#include "sim/core/errors.h"
#include "sim/core/units.h"
#include "sim/run/run_outputs.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

// A small search, enough for the cases below, so the suite stays quick.
TuneRequest Quick(const std::string& structure) {
  TuneRequest r;
  r.structure = structure;
  r.searches = 3;
  r.scan_points = 64;
  r.evaluations_per_search = 300;
  r.front_points = 2;
  return r;
}

const TuneTarget& Find(const LoopEvaluation& e, const std::string& name) {
  for (const TuneTarget& t : e.targets) {
    if (t.name == name) return t;
  }
  ADD_FAILURE() << "no target " << name;
  return e.targets.front();
}

// A proportional servo loop trades overshoot (rising with kp) against the low-frequency
// disturbance gain (|P / (1 + kp P)| -> 1 / kp, falling with kp): with both limits set to what
// kp* = 14.58 V/rad gives, kp* is the only controller that meets them, and the tuner, started 4x
// off, has to find it. The step is 5 deg, inside the amplifier's range, with no disturbance (a P
// loop would hold an offset against it).
TEST(TunerTest, RecoversAKnownControllerFromSpecsItMeetsExactly) {
  const std::vector<std::string> scene = {
      "reference.amplitude_deg=5", "disturbance.volts=0", "controller.ki=0", "controller.kd=0",
      "metrics.specs={overshoot_pct: 50, disturbance_attenuation: 1, disturbance_below_Hz: 1}"};
  const double known_kp = 14.58;
  std::vector<std::string> at_known = scene;
  at_known.push_back(fmt::format("controller.kp={}", known_kp));
  TuneRequest request = Quick("p");
  request.min_distance = 0.1;  // not binding here
  const LoopEvaluation known =
      EvaluateLoop(testing::LoadScene("servo_pid.yaml", at_known), request);
  const double overshoot = Find(known, "overshoot_pct").value;
  const double attenuation = Find(known, "disturbance_attenuation").value;
  ASSERT_GT(overshoot, 1.0);  // an underdamped loop: the overshoot spec has a say

  std::vector<std::string> exact = scene;
  exact.push_back(fmt::format("controller.kp={}", 4.0 * known_kp));
  exact.push_back(fmt::format(
      "metrics.specs={{overshoot_pct: {}, disturbance_attenuation: {}, disturbance_below_Hz: 1}}",
      overshoot, attenuation));
  const TuneOutcome o = Tune(testing::LoadScene("servo_pid.yaml", exact), request, nullptr);
  ASSERT_EQ(o.best.values.size(), 1u);
  EXPECT_NEAR(o.best.values[0] / known_kp, 1.0, 1e-4);
  EXPECT_NEAR(Find(o.best.evaluation, "overshoot_pct").value / overshoot, 1.0, 1e-4);
  EXPECT_NEAR(Find(o.best.evaluation, "disturbance_attenuation").value / attenuation, 1.0, 1e-4);
}

// A settling time of one control period is beyond any controller: the tuner must say it binds
// (the others can be met without it) and must not call the result met.
TEST(TunerTest, AnImpossibleSpecIsReportedAsBinding) {
  const ScenarioConfig base =
      testing::LoadScene("maglev_cascade.yaml", {"metrics.specs.settling_time_s=0.0001"});
  const TuneOutcome o = Tune(base, Quick("cascade:1/3,2/2"), nullptr);
  EXPECT_FALSE(o.best.met);
  EXPECT_FALSE(Find(o.best.evaluation, "settling_time_s").met());
  ASSERT_EQ(o.binding.size(), 1u);
  EXPECT_EQ(o.binding[0].name, "settling_time_s");
  ASSERT_TRUE(o.binding[0].best.has_value());
  EXPECT_GT(*o.binding[0].best, 0.0001);
  EXPECT_LT(*o.binding[0].best, 0.1);  // it settles, within the 0.1 s after the step
  // The trade-off: the settling time's best against each other spec's relaxed limit.
  EXPECT_EQ(o.front.size(), 3u * 2u);
  for (const FrontPoint& f : o.front) {
    EXPECT_EQ(f.binding, "settling_time_s");
    EXPECT_GT(f.binding_value, 0.0001);
    EXPECT_LT(f.binding_value, 0.1);
  }
}

// The exam's specs with two roll-off poles added to C1: met on the loop as it runs, and the
// tuned targets are what the tuned scene's own loop gives.
TEST(TunerTest, TheExamSpecsAreMetWithRollOffPoles) {
  const ScenarioConfig base = testing::LoadScene("maglev_cascade.yaml");
  TuneRequest request = Quick("cascade:1/3,2/2");
  request.searches = 6;
  request.scan_points = 256;
  request.evaluations_per_search = 600;
  const TuneOutcome o = Tune(base, request, nullptr);
  ASSERT_TRUE(o.best.met);
  const LoopEvaluation again = EvaluateLoop(o.structure.Apply(o.best.values), request);
  ASSERT_EQ(again.targets.size(), 6u);  // four specs, the distance, the energy
  for (std::size_t i = 0; i < again.targets.size(); ++i) {
    EXPECT_EQ(again.targets[i].value, o.best.evaluation.targets[i].value);
    EXPECT_TRUE(again.targets[i].met()) << again.targets[i].name;
  }
  // The scene's own cascade misses three of them (docs/model.md, section 6).
  int missed = 0;
  for (const TuneTarget& t : o.scene.targets) missed += t.met() ? 0 : 1;
  EXPECT_EQ(missed, 4);  // settling, overshoot, noise, and the distance 0.46 < 0.5
}

// The least-energy phase starts where the most-headroom search ends and holds every spec at
// least 1 / headroom inside its limit (or as far inside as that search got): its controller is
// never less gentle, and keeps that headroom.
TEST(TunerTest, TheLeastEnergyControllerKeepsTheHeadroomAndSpendsLess) {
  const ScenarioConfig base = testing::LoadScene("servo_pid.yaml");
  TuneRequest most = Quick("");
  most.least_energy = false;
  const TuneOutcome headroom = Tune(base, most, nullptr);
  const TuneOutcome gentle = Tune(base, Quick(""), nullptr);
  ASSERT_TRUE(headroom.best.met);
  ASSERT_TRUE(gentle.best.met);
  const auto& h = headroom.best.evaluation;
  const auto& g = gentle.best.evaluation;
  const std::size_t specs = h.targets.size() - 2;  // then the distance, the energy
  double worst = -1e9;
  for (std::size_t i = 0; i < specs; ++i) worst = std::max(worst, h.excess[i]);
  for (std::size_t i = 0; i < specs; ++i) {
    EXPECT_LE(g.excess[i], std::max(worst, -std::log(1.25)) + 1e-9) << g.targets[i].name;
  }
  EXPECT_LE(g.excess[specs], 0.0);                            // the distance from -1 held
  EXPECT_LT(g.targets.back().value, h.targets.back().value);  // the control energy
}

TEST(TunerTest, TheSameSeedGivesTheSameController) {
  const ScenarioConfig base = testing::LoadScene("servo_pid.yaml");
  const TuneOutcome a = Tune(base, Quick(""), nullptr);
  const TuneOutcome b = Tune(base, Quick(""), nullptr);
  EXPECT_EQ(a.best.values, b.best.values);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(TunerTest, TheProgressReportsEverySearch) {
  std::vector<TuneProgress> seen;
  Tune(testing::LoadScene("servo_pid.yaml"), Quick(""),
       [&](const TuneProgress& p) { seen.push_back(p); });
  // The three searches of the first phase, then the least-energy phase's two.
  ASSERT_EQ(seen.size(), 5u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(seen[i].phase, "tune");
    EXPECT_EQ(seen[i].search, i + 1);
    EXPECT_EQ(seen[i].searches, 3);
    if (i > 0) {
      EXPECT_LE(seen[i].best_worst, seen[i - 1].best_worst);
      EXPECT_GT(seen[i].evaluations, seen[i - 1].evaluations);
    }
  }
  EXPECT_EQ(seen[3].phase, "least energy");
}

TEST(TunerTest, RefusesWhatItCannotTune) {
  const ScenarioConfig servo = testing::LoadScene("servo_pid.yaml");
  EXPECT_THROW(Tune(servo, Quick("cascade"), nullptr), ConfigError);
  EXPECT_THROW(Tune(testing::LoadScene("maglev_cascade.yaml"), Quick("cascade:1/1"), nullptr),
               ConfigError);
  EXPECT_THROW(Tune(testing::LoadScene("servo_feedforward.yaml"), Quick(""), nullptr), ConfigError);
  // A request out of range names the request's field (the CLI maps it to its flag).
  for (auto [field, set] : {std::pair<std::string, void (*)(TuneRequest&)>{
                                "min_distance", [](TuneRequest& r) { r.min_distance = 1.5; }},
                            {"front_points", [](TuneRequest& r) { r.front_points = 1; }},
                            {"scan_points", [](TuneRequest& r) { r.scan_points = -1; }}}) {
    TuneRequest bad = Quick("");
    set(bad);
    try {
      Tune(servo, bad, nullptr);
      ADD_FAILURE() << field << " out of range was taken";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.location(), "TuneRequest");
      EXPECT_EQ(e.key(), field);
    }
  }
  try {
    Tune(testing::LoadScene("servo_pid.yaml", {"metrics.specs={}"}), Quick(""), nullptr);
    ADD_FAILURE() << "no spec, no tune";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sets no spec the tuner can judge"), std::string::npos);
  }
}

// The band scans find what a dense scan finds.
TEST(TunerTest, BandPeaksAreTheDenseScansExtremes) {
  const ScenarioConfig config = testing::LoadScene("maglev_cascade.yaml");
  const ScenarioLoop loop = LoopOf(config);
  const double low = 2.0 * kPi * 1500.0, high = kPi / config.time.control_period_s;
  const FrequencyPeak peak = LargestSampledGain(loop, *loop.noise_input, low, high);
  double dense = 0.0;
  for (int i = 0; i <= 20000; ++i) {
    const double w = low * std::pow(high / low, i / 20000.0);
    dense = std::max(dense, SampledGain(loop, *loop.noise_input, w));
  }
  EXPECT_NEAR(peak.value / dense, 1.0, 1e-6);
  const FrequencyPeak closest = ModulusMargin(loop, 0.1);
  double least = 1e9;
  for (int i = 0; i <= 100000; ++i) {
    const double w = 0.1 * std::pow(high / 0.1, i / 100000.0);
    least = std::min(least, std::abs(1.0 + SampledAt(*loop.sampled_open_loop, w, loop.period_s)));
  }
  EXPECT_LE(closest.value, least * (1.0 + 1e-9));
  EXPECT_NEAR(closest.value / least, 1.0, 1e-6);
}

// `--structure auto`'s ladder: the scene's structure, then one corner at a time, never fewer
// parameters than the rung before; a PID has its own structure only.
TEST(TunerTest, TheStructureLadderAddsOneCornerAtATime) {
  const ScenarioConfig cascade = testing::LoadScene("maglev_cascade.yaml");
  const std::vector<std::string> ladder = StructureLadder(cascade, 2.0);
  ASSERT_GE(ladder.size(), 4u);
  EXPECT_EQ(ladder[0], "");
  EXPECT_EQ(ladder[1], "cascade:1/2,2/2");  // the exam's C1 is 1 zero / 1 pole, C2 2 / 2
  const std::size_t scene = TunableController(cascade, "", 2.0).parameters().size();
  std::size_t previous = scene;
  for (std::size_t i = 1; i < ladder.size(); ++i) {
    const std::size_t n = TunableController(cascade, ladder[i], 2.0).parameters().size();
    EXPECT_GE(n, previous) << ladder[i];
    EXPECT_GT(n, scene) << ladder[i];
    EXPECT_LE(n, scene + 3) << ladder[i];
    previous = n;
  }
  EXPECT_EQ(StructureLadder(testing::LoadScene("servo_pid.yaml"), 2.0),
            std::vector<std::string>{""});
}

// The exam's specs with `--structure auto`: every rung before the chosen one misses a spec, the
// chosen one meets them all, and the outcome is that rung's structure tuned.
TEST(TunerTest, StructureAutoTakesTheSimplestThatMeetsEverySpec) {
  const ScenarioConfig base = testing::LoadScene("maglev_cascade.yaml");
  TuneRequest request;
  request.structure = "auto";
  const TuneOutcome o = Tune(base, request, nullptr);
  ASSERT_TRUE(o.best.met);
  ASSERT_GE(o.ladder.size(), 2u);
  for (std::size_t i = 0; i + 1 < o.ladder.size(); ++i) {
    EXPECT_FALSE(o.ladder[i].met) << o.ladder[i].text;
    EXPECT_FALSE(o.ladder[i].missed.empty()) << o.ladder[i].text;
  }
  EXPECT_TRUE(o.ladder.back().met);
  EXPECT_EQ(o.structure.description(),
            TunableController(base, o.ladder.back().text, request.span_decades).description());
  const std::vector<std::string> ladder = StructureLadder(base, request.span_decades);
  for (std::size_t i = 0; i < o.ladder.size(); ++i) EXPECT_EQ(o.ladder[i].text, ladder[i]);
}

}  // namespace
}  // namespace gearsim::sim
