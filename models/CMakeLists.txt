gearsim_add_library(gearsim_models
  SOURCES bullet_world.cc dc_motor.cc disturbance.cc gear_train.cc gear_train_params.cc mesh_constraint.cc plant.cc sensor.cc small_mlcp_solver.cc
          play_probe.cc tooth_contact.cc
          maglev_ball.cc maglev_shapes.cc position_noise.cc servo_linear_model.cc servo_plant.cc
          servo_shapes.cc
  DEPS gearsim_core PkgConfig::BULLET Eigen3::Eigen)
