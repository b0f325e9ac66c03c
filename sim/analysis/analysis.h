#pragma once
// `gearsim analyze`: the linear model of a scene's plant and loop, and what it predicts, as typed
// results; ToJson and AnalysisReport write them at the edge.

#include <Eigen/Dense>
#include <complex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "controllers/linear_analysis.h"
#include "controllers/state_feedback.h"
#include "controllers/transfer_function.h"
#include "models/maglev/maglev_ball.h"
#include "sim/analysis/backlash_prediction.h"
#include "sim/analysis/hunting_cycles.h"
#include "sim/analysis/linear_specs.h"
#include "sim/analysis/loop_response.h"
#include "sim/analysis/numeric_linearization.h"
#include "sim/analysis/tooth_mesh_analysis.h"
#include "sim/scenario/plant_descriptor.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// Poles and eigenvalues, sorted by real part, then imaginary part, both descending.
using Poles = std::vector<std::complex<double>>;

/// A loop L closed by unit negative feedback, in continuous time.
struct LoopAnalysis {
  controllers::TransferFunction loop;
  controllers::Margins margins;  // every crossover between the scan's limits
  Poles closed_loop_poles;
  bool closed_loop_stable = false;
  int open_loop_rhp_poles = 0;
  int nyquist_encirclements = 0;  // counter-clockwise, of -1
  /// Scalar factors k on L for which 1 + k L is stable.
  std::vector<controllers::GainInterval> stable_gain_bands;
  std::string broken_at;  // where L is cut, when it is not obvious (state feedback)
};

/// The loop as it runs, sampled at the control period.
struct SampledLoopAnalysis {
  double period_s = 0.0;
  std::optional<controllers::Margins> margins;  // of L(e^jwT); none for state feedback
  Poles z_poles;
  Poles s_equivalents;  // ln(z) / T, z = 0 left out
  double largest_z_pole_magnitude = 0.0;
  bool stable = false;
  double band_fraction = 0.0;  // the scene's settling band per unit step
  PredictedStep predicted_step;
};

/// The plant's model as its descriptor describes it.
using PlantAnalysis = PlantDescription;

struct ObservabilityRank {
  std::string sensor;
  int rank = 0;
};

/// Whether pure velocity feedback v = K h' can stabilize the maglev (Nyquist argument).
struct VelocityFeedback {
  struct Trial {
    double k = 0.0;
    int nyquist_encirclements = 0;
    bool closed_loop_stable = false;
  };
  int open_loop_rhp_poles = 0;
  std::vector<Trial> trials;
  bool can_stabilize = false;
  std::string why;
};

/// The model measured on the simulation next to the analytic one.
struct NumericModelAnalysis {
  NumericLinearization measured;
  Eigen::MatrixXd a_minus_analytic, b_minus_analytic;
  double a_max_relative_difference = 0.0, b_max_relative_difference = 0.0;
};

struct StateFeedbackAnalysis {
  Eigen::RowVectorXd gain;              // K
  std::optional<double> integral_gain;  // K_I
  double reference_gain = 0.0;          // Nbar (without an integral state)
  std::optional<controllers::StateFeedbackDesign> design;
  std::string estimator;                       // observer, filtered_derivative, ideal_state
  Poles observer_poles;                        // with the observer
  Poles continuous_closed_loop_poles;          // ideal state, simulated plant
  controllers::SteadyStateGains steady_state;  // y_ss = alpha r + beta d
};

/// The whole cascade, closed: L = C1 (1 + C2) P.
struct CascadeAnalysis {
  Poles closed_loop_poles;
  bool closed_loop_stable = false;
};

struct Analysis {
  std::string scenario_file;
  std::string plant_type;
  LoopUnits units{"", "", 1.0};
  PlantAnalysis plant;
  Poles open_loop_poles;
  int reachability_rank = 0;
  std::vector<ObservabilityRank> observability_ranks;
  std::string observability_note;                     // empty when there is nothing to explain
  std::optional<VelocityFeedback> velocity_feedback;  // maglev
  std::optional<controllers::TransferFunction> controller;  // a single-block controller's C(s)
  std::optional<LoopAnalysis> loop, inner_loop, outer_loop;
  std::optional<CascadeAnalysis> cascade;
  NumericModelAnalysis numeric;
  SampledLoopAnalysis sampled;
  LinearSpecVerdict specs;
  std::optional<StateFeedbackAnalysis> state_feedback;
  std::optional<BacklashPrediction> backlash;  // servo scenes with motor-load play
  std::optional<HuntingPrediction> hunting;    // the same scenes: the exact map
  std::vector<ToothMeshAnalysis> tooth_meshes;
};

/// Plant (state space and transfer function), open-loop poles, reachability and observability
/// ranks per sensor, the loop with the scene's controller (continuous), margins at every
/// crossing, closed-loop poles, stable gain bands, the Nyquist count, the sampled loop as it
/// runs, the scene's specs judged on it; for the maglev also velocity feedback.
Analysis AnalyzeScenario(const ScenarioConfig& config);

/// The same as a JSON document (`analyze --json`), units in the key names.
nlohmann::json ToJson(const Analysis& analysis);

/// A readable report of it.
std::string AnalysisReport(const Analysis& analysis);

}  // namespace gearsim::sim
