gearsim_add_library(gearsim_controllers
  SOURCES describing_function.cc linear_analysis.cc lti_controller.cc pid.cc pid_design.cc pole_placement.cc
          state_feedback.cc
          transfer_function.cc
  DEPS gearsim_core Eigen3::Eigen)
