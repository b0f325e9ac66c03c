gearsim_add_library(gearsim_run
  SOURCES metrics.cc recorder.cc run_outputs.cc run_scenario.cc simulator.cc video_export.cc
  DEPS gearsim_core gearsim_controllers gearsim_models gearsim_render gearsim_scenario yaml-cpp
       fmt::fmt nlohmann_json::nlohmann_json)
