#pragma once
// State feedback at the control period: u = -K x^ + Nbar r, or with an integral state
// u = -K_I x_I - K x^ (x_I' = y - r); x^ from a Luenberger observer, a filtered derivative, or
// (for comparison only) the plant's true state.

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "controllers/controller.h"
#include "controllers/lti_controller.h"
#include "controllers/transfer_function.h"

namespace gearsim::controllers {

enum class Estimator {
  kObserver,            // current-estimator Luenberger observer on the ZOH model
  kFilteredDerivative,  // x^ = [y / C0, s/(1 + tau s) y / C0]: the second state is y's rate
  kIdealState,          // the plant's true state (a simulation-only comparison)
};

struct StateFeedbackParams {
  /// The continuous design model x' = A x + B u, y = C x (loop units: rad and rad/s for the servo).
  StateSpace model;
  Eigen::RowVectorXd gain;              // K
  double reference_gain = 0.0;          // Nbar; unused with an integral state
  std::optional<double> integral_gain;  // K_I: x_I' = y - r, u = -K_I x_I - K x^
  Estimator estimator = Estimator::kObserver;
  /// Continuous observer poles (one per state), mapped to z = exp(p Ts) at the control period.
  std::vector<std::complex<double>> observer_poles;
  double derivative_filter_s = 0.0;  // tau of the filtered derivative
  /// Saturation; kClamp freezes the integral state while it would push the command further out.
  CommandLimits limits;
  /// Throws std::invalid_argument naming the problem (sizes, an unobservable model, a filtered
  /// derivative on a model whose second state is not the first one's rate).
  void Validate() const;
};

/// The loop broken at the plant input with the ideal state, u -> x -> K x (+ K_I x_I): for the
/// integral form the model is augmented with x_I' = C x. Unit negative feedback around it is the
/// state-feedback loop, so eig(A - B C) of the result are its continuous closed-loop poles.
StateSpace LoopAtPlantInput(const StateFeedbackParams& params, const StateSpace& plant);

/// The current estimator's gain M for x^ = x- + M (y - C x-) on a discrete model, so that the
/// prediction error e_next = (Ad - Ad M C) e has the poles exp(p Ts).
Eigen::VectorXd ObserverGain(const StateSpace& discrete,
                             const std::vector<std::complex<double>>& continuous_poles,
                             double period_s);

/// Constant-input steady state of the sampled loop: y_ss = alpha r + beta d for a constant
/// reference r and a constant voltage d added to the command after saturation (no saturation).
struct SteadyStateGains {
  double alpha = 0.0;
  double beta = 0.0;
};

/// The sampled closed loop z_next = F z + G [r; d], y = H z around `plant` (continuous, held
/// over each period; it may differ from the design model, as a model error does), with the
/// controller exactly as it runs (estimator and integral state included, no saturation). Its
/// eigenvalues are the closed-loop poles in z.
struct SampledLoop {
  Eigen::MatrixXd f, g;
  Eigen::RowVectorXd h;
};
SampledLoop SampledClosedLoop(const StateFeedbackParams& params, const StateSpace& plant,
                              double period_s);

/// The controller alone as it runs, from the measurement y to the command u with r = 0 (no
/// saturation), a discrete model at the period: states [x- or (p_prev, rate_prev), x_I].
/// Closing it around the held plant gives SampledClosedLoop's poles. Throws std::invalid_argument
/// for kIdealState (its input is the whole state, not y).
StateSpace MeasurementToCommand(const StateFeedbackParams& params, double period_s);

/// The equilibrium of that loop. Throws std::invalid_argument when it has none unique.
SteadyStateGains LoopSteadyState(const StateFeedbackParams& params, const StateSpace& plant,
                                 double period_s);

/// Reference: r (loop units). Measurement: y (loop units), or the whole state with kIdealState.
class StateFeedbackController final : public Controller {
 public:
  StateFeedbackController(const StateFeedbackParams& params, double period_s);
  Dimensions dims() const override;
  void Update(double time_s, double dt_s, std::span<const double> reference,
              std::span<const double> measurement, std::span<double> command) override;
  void Reset() override;
  void Record(SignalSink& sink) const override;

  /// The observer's gain M of x^ = x- + M (y - C x-) (empty without an observer).
  const Eigen::VectorXd& observer_gain() const { return observer_gain_; }

 private:
  void Estimate(std::span<const double> measurement);

  StateFeedbackParams params_;
  double period_s_;
  StateSpace discrete_;  // ZOH model at the control period (observer prediction)
  Eigen::VectorXd observer_gain_;
  Eigen::VectorXd predicted_;  // x-: the observer's prediction for this sample
  Eigen::VectorXd estimate_;   // x^
  std::vector<std::string> estimate_names_;
  double integral_ = 0.0;  // x_I
  double previous_output_ = 0.0;
  bool started_ = false;
  double unsaturated_ = 0.0;
};

}  // namespace gearsim::controllers
