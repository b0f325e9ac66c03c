#include "sim/analysis/hunting_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "controllers/pid.h"
#include "controllers/state_feedback.h"
#include "sim/analysis/cut_open_servo.h"
#include "sim/analysis/rest_play.h"
#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

// Event times are searched on this many substeps of a control period (a sign change of the
// event function or of its slope inside a substep is what brackets an event).
constexpr int kSubsteps = 8;
// A flank counts as reached when the gap is past it by this share of the half play: far below
// any physical length, far above the rounding of a state that was just put on the flank.
constexpr double kFlankTolerance = 1e-12;

Eigen::MatrixXd Augmented(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  const long n = a.rows();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
  m.topLeftCorner(n, n) = a;
  m.topRightCorner(n, 1) = b;
  return m;
}

// The command's range as the loop clips it: the controller's own limits, then the amplifier's.
std::pair<double, double> ClippedRange(const ScenarioConfig& config) {
  const CommandRange limits = DescriptorOf(config.controller).Limits(config.controller);
  return {std::max(-config.servo().amplifier_limit_V, limits.min),
          std::min(config.servo().amplifier_limit_V, limits.max)};
}

double ConstantDisturbance_V(const ScenarioConfig& config) {
  const models::Disturbance& d = config.servo().disturbance;
  return d.kind == models::Disturbance::Kind::kConstant ? d.volts : 0.0;
}

}  // namespace

std::string HuntingMapUnavailable(const ScenarioConfig& config) {
  const models::GearTrainParams* gears = DescriptorOf(config).GearTrain(config);
  if (!gears) return "the hunting map is for the servo's gear play";
  const models::GearTrainParams& train = *gears;
  if (train.gearhead.backlash_rad > 0.0 || train.load_sensor.backlash_rad > 0.0)
    return "the hunting map covers play in the motor-load mesh only";
  if (!(train.motor_load.backlash_rad > 0.0)) return "no play in the motor-load mesh";
  if (train.motor_load.law == models::ContactLaw::kElastic)
    return "the hunting map covers rigid contact (law dead_zone or teeth), not the elastic law";
  if (!DescriptorOf(config.controller).AtRest(config.controller, config.time.control_period_s))
    return "the hunting map covers PID and measured-output state-feedback controllers";
  if (config.servo().sensor.noise_std_V > 0.0 || config.servo().sensor.adc_bits > 0)
    return "the hunting map has no sensor noise or quantization (plant.sensor)";
  if (config.servo().disturbance.kind == models::Disturbance::Kind::kSine)
    return "the hunting map needs a constant disturbance, not a sine";
  if (config.reference.kind == Reference::Kind::kSine)
    return "the hunting map needs a constant reference after the step, not a sine";
  const auto [low, high] = ClippedRange(config);
  const double rest = -ConstantDisturbance_V(config);
  if (!(rest > low && rest < high))
    return "the disturbance needs a command outside the amplifier's range: there is no rest";
  return "";
}

HuntingMap::HuntingMap(const ScenarioConfig& config) {
  const models::MeshSpec& mesh = config.servo().train.motor_load;
  period_ = config.time.control_period_s;
  substep_ = period_ / kSubsteps;
  half_play_ = 0.5 * RestPlayOf(config).play_rad;
  restitution_ = mesh.restitution;
  const auto [low, high] = ClippedRange(config);
  const double rest = -ConstantDisturbance_V(config);
  low_V_ = low - rest;
  high_V_ = high - rest;

  const controllers::StateSpace plant = CutOpenServo(config.servo());
  const long n = plant.a.rows();
  const Eigen::VectorXd bu = plant.b.col(0);
  impulse_ = plant.b.col(1);
  Eigen::RowVectorXd gap_x = Eigen::RowVectorXd::Zero(n), rate_x = Eigen::RowVectorXd::Zero(n);
  gap_x(0) = 1.0;
  gap_x(2) = -1.0;
  rate_x(1) = 1.0;
  rate_x(3) = -1.0;
  // Engaged: the mesh torque that keeps the gap's acceleration at zero,
  // rate_x (A x + B_u u + B_tau tau) = 0.
  const double lever = rate_x.dot(impulse_);
  const Eigen::RowVectorXd torque_x = -(rate_x * plant.a) / lever;
  const double torque_u = -(rate_x * bu)(0) / lever;
  free_ = Augmented(plant.a, bu);
  engaged_ = Augmented(plant.a + impulse_ * torque_x, bu + impulse_ * torque_u);
  free_step_ = (free_ * substep_).exp();
  engaged_step_ = (engaged_ * substep_).exp();
  gap_ = Eigen::RowVectorXd::Zero(n + 1);
  rate_ = Eigen::RowVectorXd::Zero(n + 1);
  torque_ = Eigen::RowVectorXd::Zero(n + 1);
  gap_.head(n) = gap_x;
  rate_.head(n) = rate_x;
  torque_.head(n) = torque_x;
  torque_(n) = torque_u;

  const ControllerDescriptor& controller = DescriptorOf(config.controller);
  // A PID's integrator winds back by its own rule; its limits are in CommandRange already.
  if (const controllers::PidParams* pid = controller.Pid(config.controller)) {
    pid_ = *pid;
    pid_low_V_ = pid->command_min - rest;
    pid_high_V_ = pid->command_max - rest;
  }
  const controllers::StateSpace k = *controller.AtRest(config.controller, period_);
  ac_ = k.a;
  bc_ = k.b;
  cc_ = k.c;
  dc_ = k.d;
}

LoopState HuntingMap::Rest(int flank) const {
  LoopState s{Eigen::VectorXd::Zero(impulse_.size()), Eigen::VectorXd::Zero(ac_.rows()), flank};
  s.plant(0) = flank * half_play_;  // the motor side, the load at zero
  return s;
}

LoopState HuntingMap::Step(const LoopState& state, PeriodEvents* events,
                           OutputRange* between) const {
  PeriodEvents local;
  PeriodEvents& ev = events ? *events : local;
  ev = {};
  const double y = Output(state);
  double u = (cc_ * state.controller)(0) + dc_(0, 0) * y;
  LoopState next;
  next.controller = ac_ * state.controller + bc_.col(0) * y;
  if (pid_) AntiWindup(state, y, u, next);
  if (u < low_V_ || u > high_V_) {
    ev.saturated = true;
    u = std::clamp(u, low_V_, high_V_);
  }
  const long n = state.plant.size();
  Eigen::VectorXd z(n + 1);
  z.head(n) = state.plant;
  z(n) = u;
  int flank = state.flank;
  if (flank != 0) {
    // A state on a flank whose gap moves (a kick was added to it) first meets the flank or
    // leaves it; otherwise it stays while the new command still presses the sides together.
    const double into = flank * rate_.dot(z);
    const double moving = kFlankTolerance * (std::abs(z(1)) + std::abs(z(3)));
    if (into > moving) {
      flank = Arrive(z, flank, ev);
    } else if (into < -moving || !Holds(z, flank)) {
      flank = 0;
    }
  }
  next.flank = Propagate(z, flank, period_, ev, between);
  next.plant = z.head(n);
  return next;
}

// The PID's anti-windup as controllers/pid.cc runs it, on the linear model's command: the
// integrator's input v = e - Ka (u - clamp(u)) (back-calculation) or 0 while the error pushes
// further out (clamp), its feedthrough g T Ki v in the command, then the PID's own clamp.
void HuntingMap::AntiWindup(const LoopState& state, double y, double& u, LoopState& next) const {
  const controllers::PidParams& pid = *pid_;
  const double e = -y;
  const double excess = u - std::clamp(u, pid_low_V_, pid_high_V_);
  if (excess == 0.0) return;
  double input = e;
  if (pid.anti_windup == controllers::AntiWindup::kBackCalculation) {
    input -= pid.back_calculation_gain * excess;
  } else if (pid.anti_windup == controllers::AntiWindup::kClamp && excess * e > 0.0) {
    input = 0.0;
  }
  const double step = period_ * pid.ki;
  next.controller(0) = state.controller(0) + step * input;  // the integral, state 0 of the model
  u += controllers::IntegratorFeedthrough(pid.integrator) * step * (input - e);
  u = std::clamp(u, pid_low_V_, pid_high_V_);
}

int HuntingMap::Propagate(Eigen::VectorXd& z, int flank, double duration, PeriodEvents& events,
                          OutputRange* between) const {
  const double level = half_play_ * (1.0 + kFlankTolerance);
  double t = 0.0;
  for (int guard = 0; duration - t > 1e-12 * duration; ++guard) {
    if (guard > 100000)
      throw std::runtime_error("hunting map: more than 100000 events in one control period");
    const double h = std::min(substep_, duration - t);
    const bool whole = h == substep_;
    const Eigen::MatrixXd& a = flank == 0 ? free_ : engaged_;
    const Eigen::MatrixXd step =
        whole ? (flank == 0 ? free_step_ : engaged_step_) : Eigen::MatrixXd((a * h).exp());
    double event = h + 1.0;
    int reached = 0;
    if (flank == 0) {
      for (int f : {+1, -1}) {
        const double at = FirstCrossing(a, step, z, f * gap_, level, h);
        if (at < event) {
          event = at;
          reached = f;
        }
      }
    } else {
      event = FirstCrossing(a, step, z, -flank * torque_, 0.0, h);
    }
    if (between) TrackOutput(a, z, std::min(event, h), *between);
    if (event > h) {
      z = step * z;
      t += h;
      continue;
    }
    z = (a * event).exp() * z;
    t += event;
    flank = flank == 0 ? Arrive(z, reached, events) : 0;
  }
  return flank;
}

void HuntingMap::TrackOutput(const Eigen::MatrixXd& a, Eigen::VectorXd z, double h,
                             OutputRange& range) const {
  range.Include(z(2));
  range.Include(((a * h).exp() * z)(2));
  // Inside the segment theta_l turns where w_l = z(3) changes sign: each such time is a crossing
  // of -sign(w_l) w_l above 0, found on the closed form (with the excursions FirstCrossing
  // sees); the turns are far apart (a substep is an eighth of a period), a few at most.
  Eigen::RowVectorXd speed = Eigen::RowVectorXd::Zero(z.size());
  double t = 0.0;
  for (int turn = 0; turn < 8 && t < h; ++turn) {
    const double w = z(3);
    if (w == 0.0) break;
    speed(3) = w > 0.0 ? -1.0 : 1.0;
    const double left = h - t;
    const double at = FirstCrossing(a, (a * left).exp(), z, speed, 0.0, left);
    if (at > left) break;
    z = (a * at).exp() * z;
    t += at;
    range.Include(z(2));
  }
}

double HuntingMap::FirstCrossing(const Eigen::MatrixXd& a, const Eigen::MatrixXd& step,
                                 const Eigen::VectorXd& z, const Eigen::RowVectorXd& w,
                                 double level, double h) const {
  const Eigen::RowVectorXd slope = w * a;
  const auto value = [&](double t) { return (w * ((a * t).exp() * z))(0) - level; };
  const Eigen::VectorXd end = step * z;
  double lo = 0.0, hi = h;
  if ((w * end)(0) - level <= 0.0) {
    // No sign change over the substep; an excursion past the level and back would show as a
    // maximum inside it, where the slope goes from rising to falling.
    if (!((slope * z)(0) > 0.0 && (slope * end)(0) < 0.0)) return h + 1.0;
    double rising = 0.0, falling = h;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (rising + falling);
      if (mid <= rising || mid >= falling) break;
      ((slope * ((a * mid).exp() * z))(0) > 0.0 ? rising : falling) = mid;
    }
    if (value(falling) <= 0.0) return h + 1.0;
    hi = falling;
  }
  // value(lo) <= 0 < value(hi): Newton's method on the closed form, kept inside the bracket
  // (halving where a step would leave it), to the last double; the time returned is just past
  // the crossing, where value > 0.
  const double eps = std::numeric_limits<double>::epsilon();
  double t = hi;
  for (int i = 0; i < 200 && hi - lo > 4.0 * eps * hi; ++i) {
    const Eigen::VectorXd at = (a * t).exp() * z;
    const double g = (w * at)(0) - level;
    (g > 0.0 ? hi : lo) = t;
    const double d = (slope * at)(0);
    double next = t - g / d;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - t) <= 2.0 * eps * hi) {  // converged: step past the root
      for (double past = 2.0 * eps * hi; t + past < hi; past *= 2.0)
        if (value(t + past) > 0.0) return t + past;
      return hi;
    }
    t = next;
  }
  return hi;
}

int HuntingMap::Arrive(Eigen::VectorXd& z, int flank, PeriodEvents& events) const {
  ++events.impacts;
  const long n = impulse_.size();
  const double lever = rate_.head(n).dot(impulse_);  // gap speed per unit impulse
  const double e = restitution_;
  // Newton's law between the two sides: the gap's speed becomes -e times itself, momentum kept.
  z.head(n) += impulse_ * (-(1.0 + e) * (rate_ * z)(0) / lever);
  // Back onto the flank (the event was found just past it): a flight starts inside the play.
  z(0) -= (gap_ * z)(0) - flank * half_play_;
  if (e > 0.0) {
    const double leaving = -flank * (rate_ * z)(0);
    const double pushed = flank * (rate_ * (free_ * z))(0);  // towards the flank
    const bool tail_is_short =
        pushed > 0.0 && e < 1.0 && 2.0 * leaving < kChatterTail_s * pushed * (1.0 - e);
    // A bounce slower than this is resting contact whatever the push (near a change of the
    // contact torque's sign it would otherwise chatter on without end); so is one no faster
    // than the push gives over the flank's tolerance band, which the event search cannot see
    // inside of.
    const double band = kFlankTolerance * half_play_;
    const double resting_speed =
        std::max(kRestingBounce * half_play_ / period_, std::sqrt(8.0 * std::abs(pushed) * band));
    const bool resting = leaving < resting_speed;
    if (!tail_is_short && !resting) return 0;  // a flight of its own
    ++events.impacts;  // the rest of the sequence, summed: it ends at the common speed
    z.head(n) += impulse_ * (-(rate_ * z)(0) / lever);
  }
  return Holds(z, flank) ? flank : 0;
}

}  // namespace gearsim::sim
