gearsim_add_library(gearsim_analysis
  SOURCES analysis.cc analysis_json.cc analysis_report.cc backlash_prediction.cc cut_open_servo.cc rest_play.cc hunting_cycles.cc hunting_map.cc linear_specs.cc loop_plots.cc loop_response.cc
          numeric_linearization.cc sampled_run.cc tooth_mesh_analysis.cc
  DEPS gearsim_core gearsim_controllers gearsim_models gearsim_scenario gearsim_run gearsim_report yaml-cpp
       fmt::fmt nlohmann_json::nlohmann_json)
