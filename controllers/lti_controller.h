#pragma once
// Transfer-function controllers run at the control period: one block, or the maglev's cascade.

#include "controllers/controller.h"
#include "controllers/pid.h"
#include "controllers/transfer_function.h"

namespace gearsim::controllers {

/// One discretized SISO block: output y_k = C x_k + D u_k, then x_{k+1} = A x_k + B u_k.
class LtiBlock {
 public:
  LtiBlock(const TransferFunction& tf, double period_s, const DiscretizationSpec& spec);

  double Output(double input) const;
  /// The state after `input`, without committing it.
  Eigen::VectorXd NextState(double input) const;
  /// The output the block would give for `input` from `state`.
  double OutputFrom(const Eigen::VectorXd& state, double input) const;
  void Commit(const Eigen::VectorXd& state) { x_ = state; }
  void Reset() { x_.setZero(); }
  const StateSpace& model() const { return model_; }

 private:
  StateSpace model_;
  Eigen::VectorXd x_;
};

/// Limits shared by the transfer-function controllers.
struct CommandLimits {
  double min = -kInfinity;
  double max = +kInfinity;
  /// kClamp: a state update is skipped when the output is saturated and the update would push it
  /// further out (judged with the same input); kNone: states always update. (kBackCalculation is
  /// a PID notion and is rejected here.)
  AntiWindup anti_windup = AntiWindup::kClamp;
  void Validate() const;
};

/// u = C(z) (r - y), saturated. Reference and measurement in the loop's units (for the maglev,
/// deviations from the operating point in m), command in V.
class LtiController final : public Controller {
 public:
  LtiController(const TransferFunction& tf, double period_s, const DiscretizationSpec& spec,
                const CommandLimits& limits);
  Dimensions dims() const override { return {}; }
  void Update(double time_s, double dt_s, std::span<const double> reference,
              std::span<const double> measurement, std::span<double> command) override;
  void Reset() override { block_.Reset(); }
  void Record(SignalSink& sink) const override;

 private:
  LtiBlock block_;
  CommandLimits limits_;
  double unsaturated_ = 0.0;
};

/// The cascade  v = C1 (C2 (r - y) - y):  the outer block C2 acts on the tracking error and its
/// output v2 is the inner loop's reference; the inner block C1 acts on v2 - y. Both see the same
/// measurement y; v is saturated. Anti-windup (kClamp) freezes each block's update when it would
/// push the saturated v further out.
///
///   r --(+)--[C2]--v2--(+)--[C1]--v--> plant --+--> y
///        ^-                ^-                  |
///        '-----------------'-------------------'
class CascadeController final : public Controller {
 public:
  CascadeController(const TransferFunction& inner, const TransferFunction& outer, double period_s,
                    const DiscretizationSpec& spec, const CommandLimits& limits);
  Dimensions dims() const override { return {}; }
  void Update(double time_s, double dt_s, std::span<const double> reference,
              std::span<const double> measurement, std::span<double> command) override;
  void Reset() override;
  void Record(SignalSink& sink) const override;

 private:
  LtiBlock inner_;
  LtiBlock outer_;
  CommandLimits limits_;
  double inner_reference_ = 0.0;
  double unsaturated_ = 0.0;
};

}  // namespace gearsim::controllers
