find_package(benchmark REQUIRED)

# One Google Benchmark program: bench/NAME.cc linked to the given gearsim libraries; it finds the
# shipped scenes through GEARSIM_SOURCE_DIR.
function(gearsim_add_bench name)
  add_executable(${name} ${name}.cc)
  gearsim_target_defaults(${name})
  target_compile_definitions(${name} PRIVATE GEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark)
endfunction()

gearsim_add_bench(servo_bench gearsim_run gearsim_scenario)
gearsim_add_bench(render_bench gearsim_run gearsim_render gearsim_gl_osmesa)
gearsim_add_bench(batch_bench gearsim_batch gearsim_run)
gearsim_add_bench(tooth_contact_bench gearsim_run gearsim_scenario)
gearsim_add_bench(tooth_bodies_bench gearsim_models gearsim_scenario)

# The MuJoCo yardstick (docs/benchmarks.md): only where Debian's libmujoco-dev is installed. Found by its
# header and library: Debian 12's mujocoConfig.cmake names /usr/include/libqhull_r/, which only
# libqhull-dev creates, and MuJoCo's API does not need it.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  gearsim_add_bench(mujoco_bench gearsim_run gearsim_scenario ${MUJOCO_LIBRARY} fmt::fmt)
  target_include_directories(mujoco_bench SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  message(STATUS "MuJoCo found (${MUJOCO_LIBRARY}): bench/mujoco_bench")
else()
  message(STATUS "MuJoCo not found: no bench/mujoco_bench (apt-get install libmujoco-dev)")
endif()
