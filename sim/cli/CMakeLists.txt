gearsim_add_library(gearsim_cli SOURCES exit_codes.cc DEPS gearsim_core)

add_executable(gearsim main.cc tune_command.cc)
gearsim_target_defaults(gearsim)
target_link_libraries(gearsim PRIVATE gearsim_cli gearsim_core gearsim_scenario
                                      gearsim_run gearsim_analysis gearsim_design gearsim_batch gearsim_study
                                      CLI11::CLI11 fmt::fmt)
set_target_properties(gearsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS gearsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
