#include "sim/scenario.h"

#include <cmath>
#include <numbers>

namespace gearsim::sim {

double Reference::At(double time_s) const {
  if (kind == Kind::kSine) {
    if (time_s < start_s) return offset_rad;
    return offset_rad +
           amplitude_rad * std::sin(2.0 * std::numbers::pi * frequency_Hz * (time_s - start_s));
  }
  double value = 0.0;
  for (const Step& step : steps) {
    if (time_s >= step.time_s) value = step.value_rad;
  }
  return value;
}

double Reference::step_time_s() const {
  if (kind == Kind::kSine || steps.empty()) return start_s;
  return steps.back().time_s;
}

double Reference::step_size_rad() const {
  if (kind == Kind::kSine) return amplitude_rad;
  if (steps.empty()) return 0.0;
  const double before = steps.size() > 1 ? steps[steps.size() - 2].value_rad : 0.0;
  return steps.back().value_rad - before;
}

}  // namespace gearsim::sim
