#include "models/servo/servo_linear_model.h"

namespace gearsim::models {

ServoLinearModel LinearizeServo(const ServoParams& params) {
  ServoLinearModel m;
  const double r = params.motor.resistance_ohm;
  const double k = params.motor.torque_constant_Nm_per_A;
  m.total_ratio = RatiosToLoad(params.train)[0];
  m.j_eq_kg_m2 = ReflectedInertiaAtLoad(params.train);
  m.b_eq_Nm_s_per_rad = ReflectedFrictionAtLoad(params.train);
  const double nk = m.total_ratio * k;
  m.a_per_s = -(m.b_eq_Nm_s_per_rad + nk * nk / r) / m.j_eq_kg_m2;
  m.b_rad_per_V_s2 = nk / (r * m.j_eq_kg_m2);
  m.sensor_gain_V_per_rad = params.sensor.gain_V_per_rad;
  m.numerator = nk;
  m.denominator = {r * m.j_eq_kg_m2, r * m.b_eq_Nm_s_per_rad + nk * nk, 0.0};
  m.gain_rad_per_V_s = m.numerator / m.denominator[1];
  m.time_constant_s = m.denominator[0] / m.denominator[1];
  return m;
}

}  // namespace gearsim::models
