#include "sim/run/recorder.h"

#include <fmt/format.h>

#include <cmath>
#include <ostream>
#include <stdexcept>

#include "sim/core/errors.h"

namespace gearsim::sim {

void Recorder::BeginRow(double time_s) {
  GEARSIM_DEMAND(times_.empty() || column_ == names_.size());
  times_.push_back(time_s);
  column_ = 0;
}

void Recorder::Add(std::string_view name, double value) {
  if (times_.size() == 1) {
    names_.emplace_back(name);
  } else {
    GEARSIM_DEMAND(column_ < names_.size() && names_[column_] == name);
  }
  // A non-finite sample is a run that blew up, whatever signal shows it first: nothing
  // downstream (metrics, CSV, JSON) could tell it from a number.
  if (!std::isfinite(value)) {
    throw SimulationError(times_.back(), std::string(name), "not finite");
  }
  values_.push_back(value);
  ++column_;
}

std::vector<double> Recorder::Column(std::string_view name) const {
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (names_[c] != name) continue;
    std::vector<double> column(times_.size());
    for (std::size_t r = 0; r < times_.size(); ++r) column[r] = At(r, c);
    return column;
  }
  throw std::out_of_range(fmt::format("no recorded signal '{}'", name));
}

void Recorder::WriteCsv(std::ostream& out) const {
  fmt::memory_buffer buffer;
  fmt::format_to(std::back_inserter(buffer), "t_s");
  for (const auto& name : names_) fmt::format_to(std::back_inserter(buffer), ",{}", name);
  buffer.push_back('\n');
  for (std::size_t r = 0; r < times_.size(); ++r) {
    fmt::format_to(std::back_inserter(buffer), "{}", times_[r]);
    for (std::size_t c = 0; c < names_.size(); ++c) {
      fmt::format_to(std::back_inserter(buffer), ",{}", At(r, c));
    }
    buffer.push_back('\n');
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

}  // namespace gearsim::sim
