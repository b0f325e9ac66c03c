#pragma once
// The free parameters of a controller structure, as `gearsim design tune` searches them: each a
// positive magnitude searched on log10 inside a box, a gain keeping the scene's sign.

#include <yaml-cpp/yaml.h>

#include <span>
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"

namespace gearsim::sim {

struct TunedParameter {
  std::string name;     // the scene key it becomes: "kp", "inner.poles_rad_s[0]"
  std::string meaning;  // for a person: "C1's pole (rad/s)"
  double start = 0.0;   // the scene's value (or where an added corner starts), a magnitude > 0
  double low = 0.0, high = 0.0;
  bool added = false;  // a corner the structure adds to the scene's
};

/// A structure: which parameters are free, and how a set of their magnitudes becomes the scene's
/// controller.
///   PID:     kp, ki, kd, tau_L (derivative_filter_s), Ka (back_calculation_gain) as the scene's
///            anti-windup has it; "pi" fixes kd = 0, "pd" fixes ki = 0, "p" both.
///   cascade: C1 = K1 prod(1 + s/z) / prod(1 + s/p) and C2 = K2 prod(1 + s/z) / (s^n prod(1 +
///            s/p)): both gains, every zero and pole corner (rad/s); C2's integrators stay.
/// `text` "" keeps the scene's structure; "pid", "pi", "pd", "p" for a PID scene;
/// "cascade:Z1/P1,Z2/P2" gives C1 Z1 zeros and P1 poles and C2 Z2 and P2 (the scene's corners
/// first, an added pole starting at 0.3 pi / T, an added zero at the block's lowest corner). Boxes:
/// a gain within `span_decades` of the scene's, a corner in [w_min, pi / T] with w_min the plant's
/// lowest scan frequency times 10, tau_L in [0.6 T, 1 s] (forward Euler's D filter needs tau_L > T
/// / 2), Ka within span_decades of the scene's. Throws ConfigError naming `--structure` for a
/// structure the scene cannot take.
/// `--structure auto`'s ladder, simplest first: the scene's structure, then for a cascade one
/// added corner at a time, fewest parameters first and C1 before C2: a roll-off pole, then a
/// lead/lag corner (a zero and a pole), then two poles, up to three added parameters in all. A PID
/// scene has its PID alone (its filter tau_L is always tuned; the PID takes no other corner).
std::vector<std::string> StructureLadder(const ScenarioConfig& base, double span_decades);

class TunableController {
 public:
  TunableController(const ScenarioConfig& base, const std::string& text, double span_decades);

  const std::vector<TunedParameter>& parameters() const { return parameters_; }
  /// "cascade: C1 1 zero / 1 pole, C2 2 zeros / 1 integrator / 2 poles"
  const std::string& description() const { return description_; }
  /// The scene's starting magnitudes.
  std::vector<double> start() const;

  /// `base`'s configuration with the controller made of `values` (one magnitude per parameter).
  ScenarioConfig Apply(std::span<const double> values) const;
  /// The scene's `controller:` section for `values`, numbers in their shortest exact form.
  YAML::Node SceneNode(std::span<const double> values) const;

 private:
  struct Block {  // one transfer function in the time-constant form
    double gain_sign = 1.0;
    int zeros = 0, integrators = 0, poles = 0;
    int first = 0;  // index of its gain in parameters_, then zeros, then poles
  };
  // The constructor's two structures: the PID's terms, the cascade's blocks and their corners.
  void SetUpPid(const std::string& shape);
  void SetUpCascade(const std::string& text);
  int Add(std::string name, std::string meaning, double start, double low, double high);
  int AddGain(const std::string& name, const std::string& meaning, double start);
  controllers::TransferFunction BlockOf(const Block& block, std::span<const double> values) const;
  YAML::Node BlockNode(const Block& block, std::span<const double> values) const;

  bool tunes_pid() const { return kp_ >= 0; }  // else the cascade's blocks

  ScenarioConfig base_;
  double span_ = 1.0;                 // a gain is searched within start / span_ .. start * span_
  double w_min_ = 0.0, w_max_ = 0.0;  // corners within these (rad/s)
  std::vector<TunedParameter> parameters_;
  std::string description_;
  // PID: which parameter index each term has (-1: fixed at 0 or not tuned; kp is always tuned).
  int kp_ = -1, ki_ = -1, kd_ = -1, tau_ = -1, ka_ = -1;
  Block inner_, outer_;
};

}  // namespace gearsim::sim
