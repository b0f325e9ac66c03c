// The maglev loops in the nonlinear Bullet simulation, against the linear model's predictions.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "controllers/linear_analysis.h"
#include "models/maglev/maglev_ball.h"
#include "sim/core/errors.h"
#include "sim/run/run_outputs.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

using controllers::Add;
using controllers::IsHurwitz;
using controllers::Multiply;
using Poly = controllers::Polynomial;  // highest power first

// Inner loop u = k C1 (r - y) with C1 = -20 (1 + 0.05 s)/(1 + 0.002 s) (k = 1 nominal) around the
// the plant of docs/model.md, y/v = -(2g/i_eq)(1/L) / ((s + R/L)(s^2 + (b/m) s - 2g/h_eq)):
//   char(s) = (1 + 0.002 s)(s + R/L)(s^2 + (b/m) s - 2g/h_eq) + k 20 (2g/i_eq)(1/L)(1 + 0.05 s).
Poly InnerCharacteristic(double k) {
  const models::MaglevParams p;
  const models::MaglevLinearModel m = models::LinearizeMaglev(p);
  const Poly plant_den = Multiply({1.0, -m.a(2, 2)}, {1.0, -m.a(1, 1), -m.a(1, 0)});
  const double plant_num = m.a(1, 2) * m.b[2];  // -(2g/i_eq)/L
  const Poly c1_num = {-20.0 * k * 0.05, -20.0 * k};
  return Add(Multiply({0.002, 1.0}, plant_den), Multiply(c1_num, {plant_num}));
}

// The band of k for which the inner loop is stable, by bisection on the Hurwitz test.
struct Band {
  double low, high;
};
Band StableBand() {
  auto edge = [](double stable, double unstable) {
    for (int i = 0; i < 200; ++i) {
      const double mid = std::sqrt(stable * unstable);
      (IsHurwitz(InnerCharacteristic(mid)) ? stable : unstable) = mid;
    }
    return stable;
  };
  return {edge(1.0, 1e-3), edge(1.0, 1e4)};
}

RunResult RunLead(double k, double duration_s, std::vector<std::string> sets = {}) {
  sets.push_back("controller.tf.gain=" + std::to_string(-20.0 * k));
  sets.push_back("simulation.duration_s=" + std::to_string(duration_s));
  return RunScenario(testing::LoadScene("maglev_lead.yaml", sets));
}

TEST(MaglevLoopTest, InnerLoopIsStableOnlyInsideItsGainBand) {
  const Band band = StableBand();
  ASSERT_TRUE(IsHurwitz(InnerCharacteristic(1.0)));  // the nominal C1
  EXPECT_LT(band.low, 1.0);
  EXPECT_GT(band.high, 1.0);
  EXPECT_FALSE(IsHurwitz(InnerCharacteristic(0.9 * band.low)));
  EXPECT_FALSE(IsHurwitz(InnerCharacteristic(1.1 * band.high)));
  std::printf("inner-loop gain band: k in [%.4f, %.2f], C1 gain in [%.2f, %.1f]\n", band.low,
              band.high, -20.0 * band.low, -20.0 * band.high);

  // Nonlinear runs: the nominal gain holds the ball; below the band it is lost to the floor.
  const RunResult nominal = RunLead(1.0, 2.0);
  EXPECT_TRUE(nominal.events.empty());
  EXPECT_LT(std::abs(nominal.recorder.Column("y_m").back()), 2e-4);  // from 2 mm, still closing
  const RunResult weak = RunLead(0.5 * band.low, 2.0);
  ASSERT_FALSE(weak.events.empty());
  EXPECT_EQ(weak.events.front().what, "ball hit the floor");
}

// Above the band the linear loop oscillates with growing amplitude. In the nonlinear run the
// coil driver cannot go below 0 V, and that one-sided saturation caps the growth: the ball does
// not reach the magnet or the floor but keeps oscillating by about a millimetre, the driver
// saturated most of the time, where the nominal loop settles.
TEST(MaglevLoopTest, InnerLoopAboveTheBandOscillatesInASaturatedLimitCycle) {
  const Band band = StableBand();
  const RunResult strong = RunLead(1.5 * band.high, 1.0);
  const auto y = strong.recorder.Column("y_m");
  const auto late = std::vector<double>(y.end() - 2000, y.end());  // the last 0.2 s
  const auto [low, high] = std::minmax_element(late.begin(), late.end());
  EXPECT_GT(*high - *low, 2e-4);  // m, peak to peak
  EXPECT_GT(strong.metrics.saturation_time_s, 0.5);
  std::printf("above the band: late peak-to-peak %.3g mm, saturated %.3f s of 1 s, events %zu\n",
              1e3 * (*high - *low), strong.metrics.saturation_time_s, strong.events.size());
}

// C2's integrator removes the offset a constant input-voltage disturbance leaves: with the
// cascade the final gap error is zero; with C1 alone it is not.
TEST(MaglevLoopTest, CascadeRejectsAConstantInputDisturbance) {
  const std::string d = "disturbance={type: constant, volts: 0.5, start_s: 0.12}";
  const RunResult cascade = RunScenario(
      testing::LoadScene("maglev_cascade.yaml",
                         {d, "simulation.duration_s=1.0", "metrics.steady_state_window_s=0.05"}));
  EXPECT_TRUE(cascade.events.empty());
  EXPECT_NEAR(cascade.metrics.steady_state_error, 0.0, 1e-8);  // m, of a 10 um step
  const RunResult lead = RunScenario(testing::LoadScene(
      "maglev_lead.yaml", {"disturbance={type: constant, volts: 0.5, start_s: 0}",
                           "plant.initial.offset_mm=0", "simulation.duration_s=2.0"}));
  // C1 alone: the static offset  -d P(0) / (1 + C1(0) P(0))  is millimetres.
  EXPECT_GT(std::abs(lead.recorder.Column("y_m").back()), 1e-3);
  std::printf(
      "cascade: overshoot %.2f %%, settling %s, ss error %.3g m; lead alone: offset %.4g m\n",
      cascade.metrics.overshoot_pct,
      cascade.metrics.settling_time_s ? std::to_string(*cascade.metrics.settling_time_s).c_str()
                                      : "not reached",
      cascade.metrics.steady_state_error, lead.recorder.Column("y_m").back());
}

// The physics step of the maglev scenes (1e-5 s, 10 per control period): the cascade's gap
// trajectory converges at first order as the step shrinks (against the 5e-6 s run, first order
// predicts errors 3:1 at 2e-5 and 1e-5 s; observed 1.3e-8 and 4.35e-9 m), and at 1e-5 s it is
// within 0.1 % of the 5 um step.
TEST(MaglevLoopTest, PhysicsStepConverges) {
  auto run = [](const std::string& dt) {
    return RunScenario(
               testing::LoadScene("maglev_cascade.yaml", {"simulation.physics_step_s=" + dt}))
        .recorder.Column("y_m");
  };
  const auto coarse = run("2.0e-5"), nominal = run("1.0e-5"), fine = run("5.0e-6");
  double coarse_error = 0.0, nominal_error = 0.0;
  for (std::size_t k = 0; k < fine.size(); ++k) {
    coarse_error = std::max(coarse_error, std::abs(coarse[k] - fine[k]));
    nominal_error = std::max(nominal_error, std::abs(nominal[k] - fine[k]));
  }
  const double step_m = 5e-6;
  std::printf(
      "physics step: max |y - y(5e-6)| = %.3g m at 2e-5 s, %.3g m at 1e-5 s (step %.0e m)\n",
      coarse_error, nominal_error, step_m);
  EXPECT_LT(nominal_error, 0.5 * coarse_error);  // first order: a third
  EXPECT_LT(nominal_error, 1e-2 * step_m);
}

}  // namespace
}  // namespace gearsim::sim
