#pragma once
// The backlash study's report folder: summary.csv, plots/ (gnuplot scripts, their PNG and SVG),
// report.md with the tables and the describing function next to the simulation.

#include <string>

#include "sim/study/study.h"

namespace gearsim::sim {

/// Writes OUT/summary.csv, OUT/plots/*.{dat,gp,png,svg}, OUT/report.md and OUT/report.html (the
/// same, one offline page with the SVG plots inline). Plots need gnuplot on
/// PATH; without it the scripts and data are still written and report.md says so.
void WriteStudyReport(const StudyOptions& options, const StudyResult& result, double kick_time_s);

/// The simulated cycle the prediction is judged against (the kicked run's, else the run's as the
/// scene is), and the prediction's relative errors on frequency and first-harmonic amplitude.
struct DfComparison {
  bool simulated = false, predicted = false;
  double sim_frequency_Hz = 0.0, sim_first_harmonic_deg = 0.0;
  double df_frequency_Hz = 0.0, df_first_harmonic_deg = 0.0;
  double frequency_error = 0.0, first_harmonic_error = 0.0;  // (DF - sim) / sim
  bool agrees = false;                                       // both none, or both within 20 %
};
DfComparison CompareWithPrediction(const StudyRow& row);

/// A gnuplot script for plots/NAME.{png,svg}: the plot drawn on one terminal, then again as SVG.
/// `axes`: settings before the plot (a second x axis, log scales).
std::string GnuplotScript(const std::string& name, const std::string& title,
                          const std::string& xlabel, const std::string& ylabel,
                          const std::string& plot, const std::string& axes, bool log_y = false);

}  // namespace gearsim::sim
