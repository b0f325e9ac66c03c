#pragma once
// Time series of named signals, one row per control step, columns in first-seen order.

#include <string>
#include <string_view>
#include <vector>

#include "sim/core/signal_sink.h"

namespace gearsim::sim {

class Recorder final : public SignalSink {
 public:
  /// Starts a row at `time_s`; the signals added until the next BeginRow form it.
  void BeginRow(double time_s);
  void Add(std::string_view name, double value) override;

  std::size_t rows() const { return times_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& times() const { return times_; }
  /// One column; throws std::out_of_range for an unknown name.
  std::vector<double> Column(std::string_view name) const;
  double At(std::size_t row, std::size_t column) const {
    return values_[row * names_.size() + column];
  }

  /// Writes "t_s,<names...>" and one line per row; doubles as the shortest text that reads back
  /// to the same value, so the file is exact and byte-identical across identical runs.
  void WriteCsv(std::ostream& out) const;

 private:
  std::vector<std::string> names_;
  std::vector<double> times_;
  std::vector<double> values_;
  std::size_t column_ = 0;
};

}  // namespace gearsim::sim
