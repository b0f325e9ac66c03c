#include "controllers/lti_controller.h"

#include <gtest/gtest.h>

namespace gearsim::controllers {
namespace {

constexpr double kTs_s = 1e-4;
const DiscretizationSpec kTustin{Discretization::kTustin, 0.0};

double Step(Controller& c, double r, double y) {
  double u = 0.0;
  c.Update(0.0, kTs_s, {&r, 1}, {&y, 1}, {&u, 1});
  return u;
}

TEST(LtiControllerTest, StaticGainActsOnTheErrorAndSaturates) {
  LtiController c({{-20.0}, {1.0}}, kTs_s, kTustin, {-5.0, 5.0, AntiWindup::kClamp});
  EXPECT_DOUBLE_EQ(Step(c, 0.1, 0.05), -1.0);  // -20 (r - y)
  EXPECT_EQ(Step(c, 1.0, 0.0), -5.0);
}

// Integrator 100/s on a constant error 1 with output limits +-1: unsaturated, Tustin gives
// u_k = 100 T (k + 1/2). With kNone it keeps winding up; with kClamp it stops updating once the
// output is past the limit, so it leaves saturation as soon as the error reverses.
TEST(LtiControllerTest, ClampStopsTheIntegratorWindingUp) {
  const TransferFunction integrator{{100.0}, {1.0, 0.0}};
  const CommandLimits none{-1.0, 1.0, AntiWindup::kNone};
  const CommandLimits clamp{-1.0, 1.0, AntiWindup::kClamp};
  LtiController wound(integrator, kTs_s, kTustin, none);
  LtiController held(integrator, kTs_s, kTustin, clamp);
  for (int k = 0; k < 50; ++k) {
    EXPECT_NEAR(Step(wound, 1.0, 0.0), std::min(1.0, 100.0 * kTs_s * (k + 0.5)), 1e-13) << k;
    Step(held, 1.0, 0.0);
  }
  for (int k = 50; k < 1000; ++k) {
    Step(wound, 1.0, 0.0);
    Step(held, 1.0, 0.0);
  }
  // Error reversed: the held integrator comes off the limit at once, the wound one stays.
  EXPECT_LT(Step(held, -1.0, 0.0), 1.0);
  EXPECT_EQ(Step(wound, -1.0, 0.0), 1.0);
}

// Static blocks expose the cascade's sign convention: v = C1 (C2 (r - y) - y).
TEST(CascadeControllerTest, SignConventionIsInnerOnYOuterOnTheError) {
  CascadeController c({{3.0}, {1.0}}, {{2.0}, {1.0}}, kTs_s, kTustin,
                      {-1e9, 1e9, AntiWindup::kClamp});
  const double r = 0.5, y = 0.2;
  EXPECT_DOUBLE_EQ(Step(c, r, y), 3.0 * (2.0 * (r - y) - y));
}

// Outer integrator, inner gain, saturated command: with clamping the outer integral stops once
// v is saturated, so it is bounded; without, it grows with the error.
TEST(CascadeControllerTest, ClampHoldsTheOuterIntegratorUnderSaturation) {
  const TransferFunction inner{{1.0}, {1.0}};
  const TransferFunction outer{{1000.0}, {1.0, 0.0}};
  CascadeController held(inner, outer, kTs_s, kTustin, {-1.0, 1.0, AntiWindup::kClamp});
  CascadeController wound(inner, outer, kTs_s, kTustin, {-1.0, 1.0, AntiWindup::kNone});
  for (int k = 0; k < 2000; ++k) {
    Step(held, 1.0, 0.0);
    Step(wound, 1.0, 0.0);
  }
  double v_held = 0.0, v_wound = 0.0;
  const double r = -0.5, y = 0.0;  // the error reverses
  held.Update(0.0, kTs_s, {&r, 1}, {&y, 1}, {&v_held, 1});
  wound.Update(0.0, kTs_s, {&r, 1}, {&y, 1}, {&v_wound, 1});
  EXPECT_LT(v_held, 1.0);
  EXPECT_EQ(v_wound, 1.0);
}

TEST(LtiControllerTest, RejectsBackCalculation) {
  EXPECT_THROW(
      LtiController({{1.0}, {1.0}}, kTs_s, kTustin, {-1.0, 1.0, AntiWindup::kBackCalculation}),
      std::invalid_argument);
}

}  // namespace
}  // namespace gearsim::controllers
