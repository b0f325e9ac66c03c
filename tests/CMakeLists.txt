gearsim_add_test(controllers_test
  SOURCES controllers/pid_test.cc controllers/pid_design_test.cc
          controllers/transfer_function_test.cc controllers/lti_controller_test.cc
          controllers/linear_analysis_test.cc controllers/pole_placement_test.cc
          controllers/state_feedback_test.cc controllers/describing_function_test.cc
  DEPS gearsim_controllers gearsim_models)
gearsim_add_test(core_test
  SOURCES sim/core/gear_geometry_test.cc sim/core/gear_errors_test.cc
          sim/core/gear_mechanics_test.cc sim/core/text_test.cc
  DEPS gearsim_core)
gearsim_add_test(models_test
  SOURCES models/servo/dc_motor_test.cc models/servo/servo_linear_model_test.cc models/servo/gear_train_test.cc
          models/servo/backlash_test.cc models/servo/sensor_test.cc models/servo/impact_conservation_test.cc
          models/servo/small_mlcp_solver_test.cc models/maglev/maglev_ball_test.cc
          models/servo/tooth_contact_test.cc models/servo/tooth_compliance_test.cc
  DEPS gearsim_models)
# One test target per stage, each linking only its stage and those below it (the Layering ctest
# holds each test's includes to its folder's stage, as the product's).
gearsim_add_test(scenario_test
  SOURCES sim/scenario/scenario_loader_test.cc sim/scenario/controller_descriptor_test.cc
  DEPS gearsim_scenario)
gearsim_add_test(run_test
  SOURCES sim/run/scenario_record_test.cc sim/run/reference_test.cc sim/run/closed_loop_test.cc
          sim/run/metrics_test.cc sim/run/limit_cycle_test.cc sim/run/hunting_spec_test.cc
          sim/run/maglev_loop_test.cc sim/run/reported_values_test.cc
          sim/run/state_feedback_loop_test.cc
  DEPS gearsim_run gearsim_render)
gearsim_add_test(report_test
  SOURCES sim/report/run_plot_test.cc sim/report/html_report_test.cc
          sim/report/presentation_test.cc
  DEPS gearsim_report gearsim_render)
gearsim_add_test(analysis_test
  SOURCES sim/analysis/analysis_test.cc sim/analysis/analyze_variants_test.cc
          sim/analysis/sampled_run_test.cc sim/analysis/numeric_linearization_test.cc
          sim/analysis/backlash_prediction_test.cc sim/analysis/hunting_cycles_test.cc
          sim/analysis/teeth_cross_validation_test.cc
          sim/analysis/compliant_teeth_vs_elastic_test.cc
          sim/analysis/loop_plots_test.cc
  DEPS gearsim_analysis)
gearsim_add_test(batch_test
  SOURCES sim/batch/sweep_test.cc sim/batch/batch_test.cc sim/batch/worker_pool_test.cc
          sim/batch/batch_report_test.cc
  DEPS gearsim_batch gearsim_render)
gearsim_add_test(design_test
  SOURCES sim/design/design_test.cc sim/design/tuner_test.cc sim/design/tune_report_test.cc
          sim/design/hunting_tune_test.cc
  DEPS gearsim_design)
gearsim_add_test(study_test
  SOURCES sim/study/study_test.cc sim/study/cycle_maps_test.cc sim/study/wheel_errors_study_test.cc
  DEPS gearsim_study gearsim_render)
# The command line end to end, and the hostile corpus through it and through the loaders.
gearsim_add_test(cli_test
  SOURCES sim/cli/cli_test.cc sim/cli/exit_codes_test.cc sim/cli/hostile_corpus_test.cc
  DEPS gearsim_cli gearsim_batch gearsim_run gearsim_scenario)
option(GEARSIM_REQUIRE_BROWSER "Fail the report's Chromium check instead of skipping it (CI)" OFF)
if(GEARSIM_BUILD_TESTS)
  # The tests that run the gearsim executable (or open its picture module) build it first.
  foreach(test run_test report_test analysis_test batch_test design_test study_test cli_test)
    add_dependencies(${test} gearsim)
  endforeach()
  foreach(test batch_test study_test)  # the report pages drawn by Chromium
    target_compile_definitions(${test} PRIVATE
                               GEARSIM_REQUIRE_BROWSER=$<BOOL:${GEARSIM_REQUIRE_BROWSER}>)
  endforeach()
endif()

# GNU Octave's control package recomputes the linear analysis from the parameters of docs/model.md and
# compares it with `gearsim analyze --json` (tests/octave/cross_check.m).
option(GEARSIM_REQUIRE_OCTAVE "Fail to configure without Octave (CI)" OFF)
find_program(GEARSIM_OCTAVE octave)
if(NOT GEARSIM_BUILD_TESTS)
  # nothing to add
elseif(GEARSIM_OCTAVE)
  add_test(NAME OctaveCrossCheck
           COMMAND ${GEARSIM_OCTAVE} --no-gui --quiet ${PROJECT_SOURCE_DIR}/tests/octave/cross_check.m
                   $<TARGET_FILE:gearsim>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
elseif(GEARSIM_REQUIRE_OCTAVE)
  message(FATAL_ERROR "octave not found: install octave and octave-control (scripts/install_deps.sh)")
else()
  message(STATUS "octave not found: the Octave cross-check is not part of this build")
endif()

# The pictures of runs (golden images, video, anti-aliasing) and the render stage's own meshes.
gearsim_add_test(render_test
  SOURCES render/meshes_test.cc sim/run/render_test.cc sim/run/drawn_teeth_test.cc
          sim/run/antialias_test.cc
  DEPS gearsim_run gearsim_render gearsim_gl_osmesa)
# The same golden images, determinism, pointer, video and edge-filter exports drawn through EGL.
if(GEARSIM_BUILD_TESTS)
  target_compile_definitions(render_test PRIVATE GEARSIM_TEST_GL=kOsMesa
                             GEARSIM_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_executable(render_test_egl sim/run/render_test.cc sim/run/antialias_test.cc)
  gearsim_target_defaults(render_test_egl)
  target_link_libraries(render_test_egl PRIVATE gearsim_run gearsim_render gearsim_gl_egl
                                                GTest::gtest_main)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/egl)
  target_compile_definitions(render_test_egl PRIVATE GEARSIM_TEST_GL=kEgl
                             GEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             GEARSIM_CLI="$<TARGET_FILE:gearsim>"
                             GEARSIM_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/egl")
  gtest_discover_tests(render_test_egl TEST_PREFIX "Egl." WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60)
  add_dependencies(render_test gearsim)
  add_dependencies(render_test_egl gearsim)
endif()

# Batch folders under faults (full disk, killed worker, stuck point, two batches): reruns end with
# the uninterrupted summary (tests/batch_faults/).
if(GEARSIM_BUILD_TESTS)
  add_test(NAME BatchFaults
           COMMAND ${PROJECT_SOURCE_DIR}/tests/batch_faults/batch_faults_test.sh
                   $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
  set_tests_properties(BatchFaults PROPERTIES RUN_SERIAL ON)
endif()

# docs/cli.md is the commands' --help (scripts/cli_reference.py).
if(GEARSIM_BUILD_TESTS)
  add_test(NAME CliReference
           COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/cli_reference.py $<TARGET_FILE:gearsim>
                   --check ${PROJECT_SOURCE_DIR}/docs/cli.md)
endif()

# scenes/README.md's key tables are the schema's (`gearsim keys`, scripts/key_tables.py).
if(GEARSIM_BUILD_TESTS)
  add_test(NAME KeyTables
           COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/key_tables.py $<TARGET_FILE:gearsim> --check
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# The figures README.md and docs/ show that a command makes: remade and compared, one test per
# document (scripts/doc_figures.py); each fails naming its stale figures.
if(GEARSIM_BUILD_TESTS)
  execute_process(COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/doc_figures.py --documents
                  OUTPUT_VARIABLE figure_documents OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/doc_figures.py)
  foreach(document IN LISTS figure_documents)
    add_test(NAME DocFigures.${document}
             COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/doc_figures.py $<TARGET_FILE:gearsim>
                     --only ${document}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endforeach()
endif()

# A one-node Slurm cluster runs a sweep as a job array and merges it (tests/slurm/).
option(GEARSIM_REQUIRE_SLURM "Fail the Slurm test instead of skipping it without Slurm (CI)" OFF)
if(GEARSIM_BUILD_TESTS)
  add_test(NAME SlurmJobArray
           COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/job_array_test.sh $<TARGET_FILE:gearsim>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(SlurmJobArray PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL ON
                       ENVIRONMENT "GEARSIM_REQUIRE_SLURM=$<BOOL:${GEARSIM_REQUIRE_SLURM}>")
endif()

# The layering of the product (GEARSIM_LAYERS in the top-level CMakeLists.txt), and the check
# itself on a small tree with one violation of each kind, so it is known to fail when it must.
if(GEARSIM_BUILD_TESTS)
  add_executable(layering_check layering_check.cc)
  gearsim_target_defaults(layering_check)
  add_test(NAME Layering COMMAND layering_check ${PROJECT_SOURCE_DIR} ${GEARSIM_LAYERS})
  add_test(NAME LayeringCheckFindsViolations
           COMMAND layering_check ${PROJECT_SOURCE_DIR}/tests/data/layering_violations
                   ${GEARSIM_LAYERS})
  set_tests_properties(LayeringCheckFindsViolations PROPERTIES PASS_REGULAR_EXPRESSION
    "sim/core/a\\.h:3: includes \"sim/run/b\\.h\" of stage sim/run \\(level 3\\) from stage sim/core \\(level 0\\).*sim/stray\\.h:1: is in no stage.*sim/run/b\\.h:3: includes stage sim/core but sim/run/CMakeLists\\.txt does not link gearsim_core.*tests/sim/core/reaching_up_test\\.cc:2: includes stage sim/run \\(level 3\\) from a test of stage sim/core.*4 layering violation\\(s\\)")
endif()

# The Python module against the command line (tests/sim/python/, pytest): Debian's interpreter
# with numpy and pytest; in a sanitized build the sanitizers' runtimes are loaded first, as an
# instrumented module needs them in an uninstrumented python (whose own leaks are not ours).
if(GEARSIM_BUILD_TESTS AND GEARSIM_PYTHON)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
                  RESULT_VARIABLE GEARSIM_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(GEARSIM_PYTEST_MISSING AND GEARSIM_REQUIRE_PYTHON)
    message(FATAL_ERROR "${Python3_EXECUTABLE} lacks numpy or pytest: install python3-numpy "
                        "python3-pytest (scripts/install_deps.sh)")
  elseif(GEARSIM_PYTEST_MISSING)
    message(STATUS "numpy or pytest missing: the Python module's tests are not part of this build")
  else()
    set(GEARSIM_PYTEST_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1"
                           "GEARSIM_CLI=$<TARGET_FILE:gearsim>")
    if(GEARSIM_SANITIZE)
      set(GEARSIM_PRELOAD "")
      foreach(runtime asan ubsan)
        execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${runtime}.so
                        OUTPUT_VARIABLE library OUTPUT_STRIP_TRAILING_WHITESPACE)
        string(APPEND GEARSIM_PRELOAD "${library}:")
      endforeach()
      list(APPEND GEARSIM_PYTEST_ENV "LD_PRELOAD=${GEARSIM_PRELOAD}"
                                     "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"
                                     "GEARSIM_SANITIZED=1")
    endif()
    add_test(NAME PythonApi
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${PROJECT_SOURCE_DIR}/tests/sim/python
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(PythonApi PROPERTIES ENVIRONMENT "${GEARSIM_PYTEST_ENV}")
    add_dependencies(_gearsim gearsim)
  endif()
endif()
