#include "models/disturbance.h"

#include <cmath>

#include "sim/core/units.h"

namespace gearsim::models {

double Disturbance::At(double time_s) const {
  if (kind == Kind::kNone || time_s < start_s) return 0.0;
  if (kind == Kind::kConstant) return volts;
  return volts * std::sin(2.0 * kPi * frequency_Hz * (time_s - start_s));
}

}  // namespace gearsim::models
