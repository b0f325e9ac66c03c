#pragma once
// The exact one-control-period map of the servo loop with play in the motor-load mesh
// (docs/model.md, section 4b).
//
// Between two control instants the command is held, so each contact mode of the mesh is a
// linear ODE with a constant input: free in the play (the two sides of CutOpenServo apart), or
// engaged on a flank (the mesh torque is what keeps the gap's acceleration at zero). Each mode is
// propagated in closed form, z(t) = exp(A_mode t) z(0) with z = [x; u]; flank arrivals and
// separations are located as events (the first time the gap reaches +-b/2, or the engaged flank's
// torque changes sign) by bisection to machine precision; an arrival applies Newton's impact law
// with restitution e between the two inertias (momentum kept, the gap's speed reversed times e),
// and a chatter sequence (bounces against a pushing flank) is summed to its end when what is
// left of it would last less than kChatterTail_s or a bounce is slower than kRestingBounce. The
// controller is its discrete linear model, run on the sampled load angle. The loop is written in
// deviations from a rest state: with a constant reference and disturbance and the command inside
// the amplifier's range, the cycle is the same around any rest (the play is a relative coordinate,
// the plant has no stiffness), so the reference and the disturbance only shift the amplifier's
// limits.

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <optional>
#include <string>

#include "controllers/pid.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// The loop at a control instant, in deviations from rest.
struct LoopState {
  Eigen::VectorXd plant;       // CutOpenServo's states: [theta_m, w_m, theta_l, w_l] (+ i)
  Eigen::VectorXd controller;  // the discrete controller's state
  int flank = 0;               // 0: free in the play; +1 / -1: engaged at gap = +b/2 / -b/2
};

/// What one period did.
struct PeriodEvents {
  int impacts = 0;  // flank arrivals; a chatter sequence's summed tail counts one
  /// The command was clipped. A PID's anti-windup is run as the controller runs it; a
  /// state-feedback controller's is not (its linear model then differs from it).
  bool saturated = false;
};

/// The load angle's range over the continuous time of one or more periods, not only at the control
/// instants: its values at every segment's ends and where the load's speed changes sign inside
/// one (found on the closed form, as the events are).
struct OutputRange {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  void Include(double y) {
    low = std::min(low, y);
    high = std::max(high, y);
  }
  double span() const { return high - low; }
};

/// A chatter sequence is summed when what remains of it, 2 e v / (a (1 - e)) for a bounce at
/// speed v against a relative acceleration a towards the flank, is shorter than this.
inline constexpr double kChatterTail_s = 1e-9;
/// A bounce leaving the flank slower than this share of (half the play per control period) is
/// taken as resting contact: e^2 of a bounce's energy is then below 1e-18 of the cycle's.
inline constexpr double kRestingBounce = 1e-9;

/// Why a scene has no exact hunting map (empty when it has one): the servo with play in the
/// motor-load mesh only, rigid contact (dead_zone or teeth), a PID or a measured-output
/// state-feedback controller, no sensor noise or quantization, a constant or no disturbance.
std::string HuntingMapUnavailable(const ScenarioConfig& config);

class HuntingMap {
 public:
  /// The scene must have a map (HuntingMapUnavailable(config) empty).
  explicit HuntingMap(const ScenarioConfig& config);

  /// At rest with the gap at flank * b/2 (0: centred; +-1: on that flank, touching with no
  /// torque), everything else at zero.
  LoopState Rest(int flank) const;
  /// One control period: sample y, run the controller, hold its command, propagate the plant.
  /// With `between`, the load angle's continuous range over the period is added to it.
  LoopState Step(const LoopState& state, PeriodEvents* events = nullptr,
                 OutputRange* between = nullptr) const;

  static double Output(const LoopState& s) { return s.plant(2); }  // theta_l, rad
  static double Gap(const LoopState& s) { return s.plant(0) - s.plant(2); }
  double half_play_rad() const { return half_play_; }
  double period_s() const { return period_; }
  double restitution() const { return restitution_; }
  int plant_states() const { return static_cast<int>(impulse_.size()); }

 private:
  // Propagates z = [plant; u] over `duration` in mode `flank`, with events; returns the flank.
  int Propagate(Eigen::VectorXd& z, int flank, double duration, PeriodEvents& events,
                OutputRange* between) const;
  // Adds theta_l's range over [0, h] of z(t) = exp(a t) z to `range`.
  void TrackOutput(const Eigen::MatrixXd& a, Eigen::VectorXd z, double h, OutputRange& range) const;
  // The first time in (0, h] at which w z(t) > level, or h + 1 when there is none.
  double FirstCrossing(const Eigen::MatrixXd& a, const Eigen::MatrixXd& step,
                       const Eigen::VectorXd& z, const Eigen::RowVectorXd& w, double level,
                       double h) const;
  int Arrive(Eigen::VectorXd& z, int flank, PeriodEvents& events) const;
  void AntiWindup(const LoopState& state, double y, double& u, LoopState& next) const;
  bool Holds(const Eigen::VectorXd& z, int flank) const { return flank * torque_.dot(z) >= 0.0; }

  double period_ = 0.0, half_play_ = 0.0, restitution_ = 0.0;
  double low_V_ = 0.0, high_V_ = 0.0;  // the command's range, in deviations
  std::optional<controllers::PidParams> pid_;
  double pid_low_V_ = 0.0, pid_high_V_ = 0.0;  // the PID's own limits, in deviations
  double substep_ = 0.0;
  Eigen::MatrixXd free_, engaged_;            // augmented generators over z = [x; u]
  Eigen::MatrixXd free_step_, engaged_step_;  // their exponentials over one substep
  Eigen::RowVectorXd gap_, rate_, torque_;    // over z: gap, its speed, engaged mesh torque
  Eigen::VectorXd impulse_;                   // dx per unit angular impulse on the mesh
  Eigen::MatrixXd ac_, bc_, cc_, dc_;         // controller from y to u
};

}  // namespace gearsim::sim
