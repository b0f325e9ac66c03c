gearsim_add_library(gearsim_controllers SOURCES pid.cc pid_design.cc DEPS gearsim_core)
