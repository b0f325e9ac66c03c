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
gearsim_add_bench(render_bench gearsim_run gearsim_render)
gearsim_add_bench(batch_bench gearsim_batch gearsim_run)
gearsim_add_bench(tooth_contact_bench gearsim_run gearsim_scenario)
gearsim_add_bench(tooth_bodies_bench gearsim_models gearsim_scenario)
