# The plants and the Bullet adapters: what both plants share here, each plant in its folder.
gearsim_add_library(gearsim_models
  SOURCES bullet_world.cc disturbance.cc plant.cc
          servo/dc_motor.cc servo/gear_train.cc servo/gear_train_params.cc
          servo/mesh_constraint.cc servo/mesh_laws.cc servo/mesh_load_probe.cc servo/play_probe.cc servo/sensor.cc
          servo/servo_linear_model.cc servo/servo_plant.cc servo/servo_shapes.cc
          servo/small_mlcp_solver.cc servo/tooth_compliance.cc servo/tooth_contact.cc
          maglev/maglev_ball.cc maglev/maglev_shapes.cc maglev/position_noise.cc
  DEPS gearsim_core PkgConfig::BULLET Eigen3::Eigen)
