#include "sim/scenario/scenario.h"

#include <algorithm>
#include <cmath>

#include "sim/core/units.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {

LoopUnits UnitsOf(PlantKind plant) { return DescriptorOf(plant).units(); }

double Reference::At(double time_s) const {
  if (kind == Kind::kSine) {
    if (time_s < start_s) return offset;
    return offset + amplitude * std::sin(2.0 * kPi * frequency_Hz * (time_s - start_s));
  }
  double value = 0.0;
  for (const Step& step : steps) {
    if (time_s >= step.time_s) value = step.value;
  }
  return value;
}

double Reference::step_time_s() const {
  if (kind == Kind::kSine || steps.empty()) return start_s;
  return steps.back().time_s;
}

double Reference::step_size() const {
  if (kind == Kind::kSine) return amplitude;
  if (steps.empty()) return 0.0;
  const double before = steps.size() > 1 ? steps[steps.size() - 2].value : 0.0;
  return steps.back().value - before;
}

double KickBeforeWindow_s(double window_start_s, double step_time_s) {
  return window_start_s - std::min(0.5, 0.5 * (window_start_s - step_time_s));
}

double HuntingWindow_s(const MetricsConfig& metrics, double duration_s, double step_time_s) {
  return metrics.hunting_window_s.value_or(std::min(1.5, 0.5 * (duration_s - step_time_s)));
}

}  // namespace gearsim::sim
