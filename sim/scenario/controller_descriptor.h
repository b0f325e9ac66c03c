#pragma once
// What differs between the controller kinds, said once per kind: its scene section (read and
// recorded), the controller that runs, its command limits, its loop gain, and its linear models
// for the analysis. The loader, the record, the simulator, the analysis and the cycle maps ask
// the descriptor instead of switching on the kind. A new kind is a new descriptor file
// (pid_descriptor.cc, lti_descriptors.cc, state_feedback_descriptor.cc) and its parameters in
// ControllerConfig.

#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "controllers/controller.h"
#include "controllers/lti_controller.h"
#include "controllers/state_feedback.h"
#include "controllers/transfer_function.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/yaml_reader.h"

namespace gearsim::sim {

/// What a controller section is read against: the amplifier's command range (in the loop's
/// command units), the nominal linear model in loop units that state-feedback gains are designed
/// on, and the control period.
struct ControllerContext {
  double command_min = 0.0;
  double command_max = 0.0;
  controllers::StateSpace design_model;
  double control_period_s = 0.0;
};

/// The range the controller clips its command to.
struct CommandRange {
  double min = 0.0;
  double max = 0.0;
};

/// The controller in the linear loop around a plant P (loop units, D = 0).
struct LinearController {
  /// The continuous open loop L, broken where the controller meets the plant's output (or, for a
  /// controller acting on the whole state, at the plant's input).
  controllers::StateSpace open_loop;
  /// The controller as it runs at the period, from -y (its a, c shared by the input r, whose b, d
  /// are b_r, d_r); empty for a controller that closes the loop on the state itself ...
  controllers::StateSpace from_minus_y;
  Eigen::MatrixXd b_r, d_r;
  /// ... whose sampled closed loop this is.
  std::optional<controllers::SampledLoop> closed_loop;
};

class ControllerDescriptor {
 public:
  virtual ~ControllerDescriptor() = default;
  /// The values of controller.type it reads, the first the one its record writes.
  virtual std::span<const char* const> types() const = 0;
  virtual ControllerConfig::Kind kind() const = 0;

  /// Reads the section's keys of `type` (one of types()) into `c`.
  virtual void Read(YamlMap& map, const std::string& type, const ControllerContext& context,
                    ControllerConfig& c) const = 0;
  /// The section as RecordScenario writes it: every key, derived gains explicit.
  virtual YAML::Node Record(const ControllerConfig& c) const = 0;

  /// The controller that runs, at the control period.
  virtual std::unique_ptr<controllers::Controller> Make(const ControllerConfig& c,
                                                        double period_s) const = 0;
  virtual CommandRange Limits(const ControllerConfig& c) const = 0;
  /// The loop gain times g (the cycle maps' gain axis): every gain from the measurement or the
  /// reference to the command. PID: kp, ki, kd (filter, limits and back-calculation gain kept).
  /// State feedback: K, Nbar and K_I (observer kept). A transfer function's numerator; a
  /// cascade's inner numerator (it acts on both paths).
  virtual void ScaleGains(ControllerConfig& c, double g) const = 0;

  /// The controller as continuous transfer-function blocks for the classic loop analysis: one
  /// block for a single loop, inner then outer for a cascade; none for state feedback.
  virtual std::vector<controllers::TransferFunction> Blocks(const ControllerConfig& c) const = 0;
  virtual LinearController Linear(const ControllerConfig& c, const controllers::StateSpace& plant,
                                  double period_s) const = 0;
  /// The controller as it runs, from the measured loop output to the command at rest (r = 0,
  /// no saturation), a discrete model at the period, for the backlash predictions and maps;
  /// nullopt for the kinds they do not cover: transfer functions and cascades, and a state
  /// feedback on the ideal state (its input is the whole state, not the measurement).
  virtual std::optional<controllers::StateSpace> AtRest(const ControllerConfig& c,
                                                        double period_s) const = 0;

  /// The kind's parameters, for the analyses that are about that kind; nullptr for the others.
  virtual const controllers::PidParams* Pid(const ControllerConfig&) const { return nullptr; }
  virtual const controllers::StateFeedbackParams* StateFeedback(const ControllerConfig&) const {
    return nullptr;
  }
};

/// The amplifier's range with the `anti_windup` key the clamping kinds share (clamp | none):
/// what a transfer function, a cascade and a state feedback clip their command to.
controllers::CommandLimits ReadClampedRange(YamlMap& map, const ControllerContext& context);

const ControllerDescriptor& DescriptorOf(const ControllerConfig& c);
/// The descriptor that reads controller.type `type`, or nullptr.
const ControllerDescriptor* ControllerDescriptorOfType(const std::string& type);
/// Every kind's descriptor, and each in its own file.
std::span<const ControllerDescriptor* const> AllControllerDescriptors();
const ControllerDescriptor& PidDescriptor();
const ControllerDescriptor& TransferFunctionDescriptor();
const ControllerDescriptor& CascadeDescriptor();
const ControllerDescriptor& StateFeedbackDescriptor();

}  // namespace gearsim::sim
