#include "sim/analysis/cut_open_servo.h"

#include <Eigen/Dense>

#include "models/servo/gear_train.h"

namespace gearsim::sim {

controllers::StateSpace CutOpenServo(const models::ServoParams& servo) {
  const models::SidesOfMotorLoad sides = models::InertiasAcrossMotorLoad(servo.train);
  const double j1 = sides.driver_kg_m2, j2 = sides.driven_kg_m2;
  const double n = models::RatiosToLoad(servo.train)[0], k = servo.motor.torque_constant_Nm_per_A;
  const double r = servo.motor.resistance_ohm, l = servo.motor.inductance_H;
  const double b1 = servo.train.rotor_friction_Nm_s_per_rad * n * n;
  const double b2 = servo.train.load_friction_Nm_s_per_rad;
  const int size = l > 0.0 ? 5 : 4;
  controllers::StateSpace s{Eigen::MatrixXd::Zero(size, size), Eigen::MatrixXd::Zero(size, 2),
                            Eigen::MatrixXd::Zero(2, size), Eigen::MatrixXd::Zero(2, 2)};
  s.a(0, 1) = 1.0;
  s.a(2, 3) = 1.0;
  s.a(3, 3) = -b2 / j2;
  s.b(3, 1) = 1.0 / j2;   // +tau on the load
  s.b(1, 1) = -1.0 / j1;  // -tau on the motor side
  if (l > 0.0) {          // L i' = u - R i - k n w_m;  J1 w_m' = n k i - b1 w_m - tau
    s.a(4, 4) = -r / l;
    s.a(4, 1) = -k * n / l;
    s.b(4, 0) = 1.0 / l;
    s.a(1, 4) = n * k / j1;
    s.a(1, 1) = -b1 / j1;
  } else {  // J1 w_m' = (n k / R) (u - k n w_m) - b1 w_m - tau
    s.a(1, 1) = -(b1 + n * n * k * k / r) / j1;
    s.b(1, 0) = n * k / (r * j1);
  }
  s.c(0, 2) = 1.0;
  s.c(1, 0) = 1.0;
  s.c(1, 2) = -1.0;
  return s;
}

}  // namespace gearsim::sim
