gearsim_add_library(gearsim_sim
  SOURCES analysis.cc backlash_prediction.cc batch.cc controller_loader.cc design.cc loop_model.cc limit_cycle.cc loop_response.cc numeric_linearization.cc metrics.cc recorder.cc run.cc scenario.cc scenario_loader.cc
          simulator.cc study.cc study_report.cc sweep.cc video_export.cc worker_pool.cc yaml_reader.cc
  DEPS gearsim_core gearsim_models gearsim_controllers gearsim_render yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)

string(TOUPPER "${CMAKE_BUILD_TYPE}" GEARSIM_BUILD_TYPE_UPPER)
set_source_files_properties(run.cc PROPERTIES COMPILE_DEFINITIONS
  "GEARSIM_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";GEARSIM_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";GEARSIM_CXX_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${GEARSIM_BUILD_TYPE_UPPER}}\";GEARSIM_SANITIZERS=\"${GEARSIM_SANITIZE}\"")

add_executable(gearsim main.cc)
gearsim_target_defaults(gearsim)
target_link_libraries(gearsim PRIVATE gearsim_sim CLI11::CLI11)
set_target_properties(gearsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
