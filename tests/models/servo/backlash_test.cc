// Backlash in the motor-load mesh against an independent 1-D event-driven reference.
//
//   motor side J1 = J_m N^2 + J_mg          load side J2 = J_lg + J_sg      (at the load axis)
//   J1 w1' = p v - c w1   (p = N k / R, c = (N k)^2 / R)        J2 w2' = 0 while free
//   gap  delta = theta2 - theta1,  |delta| <= b/2;  at a flank both move as one (J1 + J2),
//   plastic impact (e = 0): w = (J1 w1 + J2 w2) / (J1 + J2).
//
//          driver                 driven
//   [ J1 ]----| flank   b   flank |----[ J2 ]
//
// Every phase has a closed form w(t) = w_inf + (w0 - w_inf) e^(-t/T); impacts are roots of
// delta(t) = +-b/2 found by scanning and bisection; separations happen when the contact force
// J2 w' would pull. No Bullet, no code shared with the model under test.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "models/servo/servo_linear_model.h"
#include "models/servo/servo_plant.h"
#include "sim/core/units.h"

namespace gearsim::models {
namespace {

struct FirstOrder {  // J w' = p v - c w, closed form from (theta0, w0)
  double inertia, p, c, volts, theta0, w0;
  double w_inf() const { return c > 0 ? p * volts / c : 0.0; }
  double tau() const { return inertia / c; }
  double Speed(double t) const {
    if (c == 0.0) return w0;
    return w_inf() + (w0 - w_inf()) * std::exp(-t / tau());
  }
  double Angle(double t) const {
    if (c == 0.0) return theta0 + w0 * t;
    return theta0 + w_inf() * t - (w0 - w_inf()) * tau() * std::expm1(-t / tau());
  }
  double Acceleration(double t) const { return (p * volts - c * Speed(t)) / inertia; }
};

struct ReferenceResult {
  std::vector<double> impact_times_s;
  std::vector<double> separation_times_s;
  std::vector<double> separation_gap_acceleration;  // rad/s^2, |d^2 delta / dt^2| as they part
  double final_load_angle_rad = 0.0;
};

// Voltage schedule: `volts[i]` from `switch_s[i]` on; all phases analytic.
ReferenceResult EventDrivenReference(double j1, double j2, double p, double c, double backlash_rad,
                                     const std::vector<double>& switch_s,
                                     const std::vector<double>& volts, double end_s) {
  ReferenceResult out;
  const double half = 0.5 * backlash_rad;
  double t = 0.0, theta1 = 0.0, w1 = 0.0, theta2 = -half, w2 = 0.0;
  int flank = -1;  // -1 lower, +1 upper, 0 free
  std::size_t segment = 0;
  while (t < end_s - 1e-12) {
    while (segment + 1 < switch_s.size() && switch_s[segment + 1] <= t + 1e-12) ++segment;
    const double v = volts[segment];
    const double segment_end = segment + 1 < switch_s.size() ? switch_s[segment + 1] : end_s;
    if (flank != 0) {
      FirstOrder together{j1 + j2, p, c, v, theta1, (j1 * w1 + j2 * w2) / (j1 + j2)};
      // Contact force on the driven side is J2 w'; at the lower flank it must push (>= 0).
      if (flank * together.Acceleration(0.0) > 0.0) {  // pulls: separate now
        flank = 0;
        out.separation_times_s.push_back(t);
        // The driven side coasts (no torque on it): the gap opens at the driver's acceleration.
        const FirstOrder driver{j1, p, c, v, theta1, w1};
        out.separation_gap_acceleration.push_back(std::abs(driver.Acceleration(0.0)));
        continue;
      }
      const double dt = segment_end - t;
      theta1 = together.Angle(dt);
      w1 = w2 = together.Speed(dt);
      theta2 = theta1 + flank * half;
      t = segment_end;
      continue;
    }
    FirstOrder driver{j1, p, c, v, theta1, w1};
    FirstOrder driven{j2, 0.0, 0.0, v, theta2, w2};
    auto excess = [&](double s, int side) {
      return side * (driven.Angle(s) - driver.Angle(s)) - half;
    };
    const double span = segment_end - t;
    double hit = -1.0;
    int side = 0;
    const int scan = 20000;
    for (int i = 1; i <= scan && hit < 0; ++i) {
      const double s = span * i / scan;
      for (int candidate : {-1, 1}) {
        if (excess(s, candidate) >= 0.0) {
          double lo = span * (i - 1) / scan, hi = s;
          for (int it = 0; it < 200; ++it) {
            const double mid = 0.5 * (lo + hi);
            (excess(mid, candidate) >= 0.0 ? hi : lo) = mid;
          }
          hit = hi;
          side = candidate;
          break;
        }
      }
    }
    if (hit < 0) {
      theta1 = driver.Angle(span), w1 = driver.Speed(span);
      theta2 = driven.Angle(span), w2 = driven.Speed(span);
      t = segment_end;
      continue;
    }
    theta1 = driver.Angle(hit), w1 = driver.Speed(hit);
    w2 = driven.Speed(hit);
    theta2 = theta1 + side * half;
    t += hit;
    out.impact_times_s.push_back(t);
    flank = side;
  }
  out.final_load_angle_rad = theta2;
  return out;
}

constexpr double kBacklash_rad = DegToRad(1.0);
const std::vector<double> kSwitch_s = {0.0, 0.2, 0.4, 0.6};
const std::vector<double> kVolts = {5.0, -5.0, 5.0, -2.0};
constexpr double kEnd_s = 0.8;

struct BulletRun {
  std::vector<double> impact_times_s;      // end of the step whose row first caught the teeth
  std::vector<double> separation_times_s;  // start of the first free step
  std::vector<double> load_angle_rad;      // per step
  std::vector<double> gap_speed_rad_s;     // per step
  double final_load_angle_rad = 0.0;
};

// The play sits in `mesh`; the other couplings are rigid. Bodies up to the mesh's driver form
// the motor side, the rest the load side.
int FirstDrivenBody(Mesh mesh) { return static_cast<int>(mesh) + 1; }

BulletRun RunBullet(ServoParams params, double dt_s, Mesh mesh = Mesh::kMotorLoad) {
  (mesh == Mesh::kGearhead ? params.train.gearhead : params.train.motor_load).backlash_rad =
      kBacklash_rad;
  ServoPlant plant(params);
  const auto ratio = RatiosToLoad(params.train);
  // Start at rest on the lower flank: the driven side lags by half the play (in driven-wheel
  // rad; the 1:1 external train makes that the same angle at every wheel past the gearhead).
  for (int body = FirstDrivenBody(mesh); body < 4; ++body) {
    plant.train().SetState(static_cast<Body>(body), -0.5 * kBacklash_rad * ratio[body], 0.0);
  }
  const Body driver = static_cast<Body>(FirstDrivenBody(mesh) - 1);
  const Body driven = static_cast<Body>(FirstDrivenBody(mesh));
  const double image = ratio[static_cast<int>(driven)] / ratio[static_cast<int>(driver)];
  BulletRun run;
  const long steps = std::lround(kEnd_s / dt_s);
  bool touching = true;
  std::size_t segment = 0;
  for (long k = 0; k < steps; ++k) {
    const double t = k * dt_s;
    while (segment + 1 < kSwitch_s.size() && kSwitch_s[segment + 1] <= t + 1e-12) ++segment;
    HoldCommand(plant, {&kVolts[segment], 1}, k, 1, dt_s);
    const bool now = plant.train().contact_state(mesh) != ContactState::kFree;
    if (now && !touching) run.impact_times_s.push_back(t + dt_s);
    if (!now && touching) run.separation_times_s.push_back(t);
    touching = now;
    run.load_angle_rad.push_back(plant.train().angle_rad(Body::kLoadGear));
    run.gap_speed_rad_s.push_back(plant.train().speed_rad_s(driven) -
                                  image * plant.train().speed_rad_s(driver));
  }
  run.final_load_angle_rad = plant.train().angle_rad(Body::kLoadGear);
  return run;
}

ReferenceResult Reference(const ServoParams& params, Mesh mesh = Mesh::kMotorLoad) {
  const auto j = ResolveInertias(params.train);
  const auto ratio = RatiosToLoad(params.train);
  double j1 = 0.0, j2 = 0.0;  // at the load axis (= the driven wheel's axis, 1:1)
  for (int body = 0; body < 4; ++body) {
    (body < FirstDrivenBody(mesh) ? j1 : j2) += j[body] * ratio[body] * ratio[body];
  }
  const double nk = ratio[0] * params.motor.torque_constant_Nm_per_A;
  const double r = params.motor.resistance_ohm;
  return EventDrivenReference(j1, j2, nk / r, nk * nk / r, kBacklash_rad, kSwitch_s, kVolts,
                              kEnd_s);
}

// After each reversal the driven side coasts free across the play; the impact times of the
// Bullet run (dead-zone rows) agree with the reference to within one physics step. Checked for
// play in the motor-load mesh and, separately, in the gearhead (the play is then between the
// rotor alone and the three wheels).
void ExpectImpactsMatchReference(Mesh mesh) {
  ServoParams params;
  const ReferenceResult reference = Reference(params, mesh);
  ASSERT_EQ(reference.impact_times_s.size(), 3u);  // one impact after each reversal
  const double dt = 1e-4;
  const BulletRun run = RunBullet(params, dt, mesh);
  ASSERT_EQ(run.impact_times_s.size(), reference.impact_times_s.size());
  ASSERT_EQ(run.separation_times_s.size(), reference.separation_times_s.size());
  for (std::size_t i = 0; i < reference.impact_times_s.size(); ++i) {
    EXPECT_NEAR(run.impact_times_s[i], reference.impact_times_s[i], dt) << "impact " << i;
    EXPECT_NEAR(run.separation_times_s[i], reference.separation_times_s[i], dt)
        << "separation " << i;
    // Free flight time: the driven side needs this long to cross the play.
    const double free_reference = reference.impact_times_s[i] - reference.separation_times_s[i];
    const double free_bullet = run.impact_times_s[i] - run.separation_times_s[i];
    EXPECT_NEAR(free_bullet, free_reference, 2 * dt) << "free time " << i;
    EXPECT_GT(free_reference, 1e-3);  // the play matters: tens of physics steps of free flight
  }
  // The first-order integration error of the motor side (see the open-loop test in
  // gear_train_test.cc): observed 1.85e-3 rad after 0.8 s; impact times within 5 us.
  EXPECT_NEAR(run.final_load_angle_rad, reference.final_load_angle_rad, 4e-3);
}

TEST(BacklashTest, MotorLoadPlayMatchesTheEventDrivenReference) {
  ExpectImpactsMatchReference(Mesh::kMotorLoad);
}

TEST(BacklashTest, GearheadPlayMatchesTheEventDrivenReference) {
  ExpectImpactsMatchReference(Mesh::kGearhead);
}

// The teeth law against the same reference, open loop from the middle of the play at 5 V: the
// motor side crosses half the play and its teeth meet the load's. The motor gear's teeth are
// thinned for 1 deg of computed play; the involutes are exact (GJK on their support function),
// so the first flank contact agrees within a step, like the rows' (the lumped law, run beside).
TEST(BacklashTest, FirstToothContactMatchesTheEventDrivenReference) {
  const double dt = 1e-4;
  double first[2] = {0.0, 0.0};
  for (const ContactLaw law : {ContactLaw::kTeeth, ContactLaw::kDeadZone}) {
    ServoParams params;
    params.train.motor_load.law = law;
    params.train.motor_load.backlash_rad = kBacklash_rad;
    if (law == ContactLaw::kTeeth) {
      params.train.motor_gear.thinning_m = ThinningForPlay(
          params.train.motor_gear, params.train.load_gear, 0.0, kBacklash_rad, true);
    }
    ServoPlant plant(params);
    const double volts = 5.0;
    long k = 0;
    while (plant.train().contact_state(Mesh::kMotorLoad) == ContactState::kFree && k < 10000) {
      HoldCommand(plant, {&volts, 1}, k++, 1, dt);
    }
    first[law == ContactLaw::kTeeth ? 0 : 1] = k * dt;
  }
  // The reference: the motor side J1 from rest, the load side J2 at rest, half the play apart.
  ServoParams params;
  const auto j = ResolveInertias(params.train);
  const auto ratio = RatiosToLoad(params.train);
  const double j1 = j[0] * ratio[0] * ratio[0] + j[1] * ratio[1] * ratio[1];
  const double nk = ratio[0] * params.motor.torque_constant_Nm_per_A;
  const FirstOrder motor{
      j1, nk / params.motor.resistance_ohm, nk * nk / params.motor.resistance_ohm, 5.0, 0.0, 0.0};
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (motor.Angle(mid) >= 0.5 * kBacklash_rad ? hi : lo) = mid;
  }
  EXPECT_GT(hi, 20 * dt);  // tens of steps of free flight: the test can tell them apart
  EXPECT_NEAR(first[0], hi, dt + 1e-9);
  EXPECT_NEAR(first[1], hi, dt + 1e-9);
  EXPECT_NEAR(first[0], first[1], dt + 1e-9);
}

// The teeth law through the whole reference run (5 V, reversals at 0.2, 0.4 and 0.6 s): one
// impact after each reversal and no other, as in the reference: a pair engaging on the path of
// contact hands the load over without a kick. Tolerances, stated before the run: an impact is
// recorded at the end of the step whose flanks come within the contact band, within one step of
// the exact time (the band, 5 um, closes in far less than a step at these speeds); a separation
// only once the flanks are the band apart, which the gap, opening from rest at the driver's
// acceleration a, reaches after sqrt(2 band / (r_b a)) (r_b the load's base radius), within two
// steps.
TEST(BacklashTest, ToothImpactsAndSeparationsMatchTheEventDrivenReference) {
  ServoParams params;
  params.train.motor_load.law = ContactLaw::kTeeth;
  params.train.motor_gear.thinning_m =
      ThinningForPlay(params.train.motor_gear, params.train.load_gear, 0.0, kBacklash_rad, true);
  const ReferenceResult reference = Reference(params);
  ASSERT_EQ(reference.impact_times_s.size(), 3u);
  const double dt = 1e-4;
  const BulletRun run = RunBullet(params, dt);
  ASSERT_EQ(run.impact_times_s.size(), reference.impact_times_s.size());
  ASSERT_EQ(run.separation_times_s.size(), reference.separation_times_s.size());
  const double band_rad =
      params.train.tooth_contact.contact_band_m / params.train.load_gear.base_radius_m();
  for (std::size_t i = 0; i < reference.impact_times_s.size(); ++i) {
    EXPECT_NEAR(run.impact_times_s[i], reference.impact_times_s[i], dt) << "impact " << i;
    const double opening = std::sqrt(2.0 * band_rad / reference.separation_gap_acceleration[i]);
    EXPECT_NEAR(run.separation_times_s[i], reference.separation_times_s[i] + opening, 2 * dt)
        << "separation " << i << " (band opens in " << opening << " s)";
  }
}

// The output stays still until the input has turned through the play: while free, the load's
// speed does not change at all (no friction on it).
TEST(BacklashTest, LoadCoastsAtConstantSpeedInsideThePlay) {
  ServoParams params;
  const BulletRun run = RunBullet(params, 1e-4);
  const long separation = std::lround(run.separation_times_s[0] / 1e-4);
  const long impact = std::lround(run.impact_times_s[0] / 1e-4);
  ASSERT_GT(impact - separation, 10);
  const double w0 = (run.load_angle_rad[separation + 1] - run.load_angle_rad[separation]) / 1e-4;
  for (long k = separation + 2; k < impact - 1; ++k) {
    const double w = (run.load_angle_rad[k] - run.load_angle_rad[k - 1]) / 1e-4;
    ASSERT_NEAR(w, w0, 1e-6 * std::abs(w0)) << k;
  }
}

// Restitution e: the relative speed right after the impact is -e times the approach speed.
TEST(BacklashTest, RestitutionReversesTheApproachSpeed) {
  ServoParams params;
  params.train.motor_load.restitution = 0.5;
  const double dt = 1e-4;
  const BulletRun run = RunBullet(params, dt);
  ASSERT_FALSE(run.impact_times_s.empty());
  const long impact = std::lround(run.impact_times_s[0] / dt) - 1;  // the landing step
  const double approach = run.gap_speed_rad_s[impact - 1];
  const double after = run.gap_speed_rad_s[impact + 1];
  // One step of motor acceleration (|w1'| < 3e3 rad/s^2) separates "after" from the ideal.
  EXPECT_NEAR(after, -0.5 * approach, 3e3 * dt * 2);
  EXPECT_GT(std::abs(approach), 1.0);
}

// The elastic law with rising stiffness (and damping large enough to make the impacts plastic)
// converges to the rigid dead zone with e = 0: the deviation of the load angle falls with k.
TEST(BacklashTest, StiffElasticConvergesToDeadZone) {
  const double dt = 2.5e-5;
  ServoParams rigid;
  const BulletRun reference = RunBullet(rigid, dt);
  double previous = INFINITY;
  for (double stiffness : {20.0, 80.0, 320.0}) {
    ServoParams elastic;
    elastic.train.motor_load.law = ContactLaw::kElastic;
    elastic.train.motor_load.stiffness_Nm_per_rad = stiffness;
    elastic.train.motor_load.damping_Nm_s_per_rad = 0.5;
    const BulletRun run = RunBullet(elastic, dt);
    double deviation = 0.0;
    for (std::size_t k = 0; k < run.load_angle_rad.size(); ++k) {
      deviation =
          std::max(deviation, std::abs(run.load_angle_rad[k] - reference.load_angle_rad[k]));
    }
    EXPECT_LT(deviation, 0.7 * previous) << "k = " << stiffness;
    previous = deviation;
  }
  // Observed 9.2e-3, 4.0e-3, 1.9e-3 rad: about k^-0.55.
  EXPECT_LT(previous, 3e-3);  // rad, against a 17 mrad play
}

// The elastic law's two dampers at the first step of contact (docs/model.md section 4): the load,
// kicked inside the play with the motor at rest, reaches the flank at the kick's speed. There the
// penetration p is below one step's travel, so d p' is far above k p: capped, the torque is the
// spring's twice (k p + min(k p, d p')); linear, it is k p + d p' in full.
TEST(BacklashTest, ElasticDamperIsCappedAtTheSpringOrLinear) {
  const double dt = 1e-4, kick = 1.0, k = 10.0, d = 0.01;
  for (const ElasticDamper damper : {ElasticDamper::kCapped, ElasticDamper::kLinear}) {
    ServoParams params;
    params.train.motor_load.backlash_rad = kBacklash_rad;
    params.train.motor_load.law = ContactLaw::kElastic;
    params.train.motor_load.stiffness_Nm_per_rad = k;
    params.train.motor_load.damping_Nm_s_per_rad = d;
    params.train.motor_load.damper = damper;
    params.load_kick = {0.5 * dt, kick};
    ServoPlant plant(params);
    const double zero = 0.0;
    double previous = plant.train().gap_rad(Mesh::kMotorLoad), torque = 0.0, p = 0.0, speed = 0.0;
    for (long n = 0; n < 1000 && torque == 0.0; ++n) {
      const double before = plant.train().gap_rad(Mesh::kMotorLoad);
      HoldCommand(plant, {&zero, 1}, n, 1, dt);
      torque = std::abs(plant.train().mesh_torque_Nm(Mesh::kMotorLoad));
      p = std::abs(before) - 0.5 * kBacklash_rad;
      speed = std::abs(before - previous) / dt;  // free flight: the gap's speed
      previous = before;
    }
    ASSERT_GT(torque, 0.0);
    ASSERT_GT(p, 0.0);
    ASSERT_GT(d * speed, 5.0 * k * p);  // the first step: the damper far above the spring
    if (damper == ElasticDamper::kCapped) {
      EXPECT_NEAR(torque, 2.0 * k * p, 1e-9 * torque);
    } else {
      EXPECT_NEAR(torque, k * p + d * speed, 1e-2 * torque);
    }
  }
}

// A load kick is an angular impulse J2 dw on the load side: inside the play only the load side
// takes it (speed dw exactly); with no play the whole train shares it, J2 dw / (J1 + J2)
// (angular momentum; the back-EMF brakes with the speed at the start of a step, zero here).
TEST(BacklashTest, LoadKickIsAnImpulseOnTheLoadSide) {
  const double kick = 0.5, dt = 1e-4;
  for (const double play : {kBacklash_rad, 0.0}) {
    ServoParams params;
    params.train.motor_load.backlash_rad = play;
    params.load_kick = {3 * dt + 0.5 * dt, kick};
    ServoPlant plant(params);
    const double zero = 0.0;
    for (int k = 0; k < 5; ++k) {
      HoldCommand(plant, {&zero, 1}, k, 1, dt);
      const double load = plant.train().speed_rad_s(Body::kLoadGear);
      const double motor = plant.train().speed_rad_s(Body::kMotorGear);
      if (k < 3) {
        EXPECT_EQ(load, 0.0) << k;
        continue;
      }
      const auto j = ResolveInertias(params.train);
      const auto ratio = RatiosToLoad(params.train);
      double j1 = 0.0, j2 = 0.0;
      for (int body = 0; body < 4; ++body)
        (body < 2 ? j1 : j2) += j[body] * ratio[body] * ratio[body];
      if (play > 0) {
        EXPECT_NEAR(load, kick, 1e-9 * kick) << k;
        EXPECT_NEAR(motor, 0.0, 1e-12) << k;
      } else if (k == 3) {
        EXPECT_NEAR(load, kick * j2 / (j1 + j2), 1e-9 * kick) << k;
        EXPECT_NEAR(motor, load, 1e-9) << k;
      }
    }
  }
}

}  // namespace
}  // namespace gearsim::models
