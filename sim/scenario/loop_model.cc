#include "sim/scenario/loop_model.h"

#include "models/servo/servo_linear_model.h"

namespace gearsim::sim {

controllers::StateSpace ServoLoopModel(const models::ServoParams& servo) {
  const models::ServoLinearModel m = models::LinearizeServo(servo);
  controllers::StateSpace s;
  s.a = Eigen::MatrixXd(2, 2);
  s.a << 0.0, 1.0, 0.0, m.a_per_s;
  s.b = Eigen::MatrixXd(2, 1);
  s.b << 0.0, m.b_rad_per_V_s2;
  s.c = Eigen::MatrixXd(1, 2);
  s.c << 1.0, 0.0;
  s.d = Eigen::MatrixXd::Zero(1, 1);
  return s;
}

controllers::StateSpace MaglevLoopModel(const models::MaglevParams& maglev) {
  const models::MaglevLinearModel m = models::LinearizeMaglev(maglev);
  controllers::StateSpace s;
  s.a = m.a;
  s.b = m.b;
  s.c = Eigen::MatrixXd(1, 3);
  s.c << 1.0, 0.0, 0.0;
  s.d = Eigen::MatrixXd::Zero(1, 1);
  return s;
}

}  // namespace gearsim::sim
