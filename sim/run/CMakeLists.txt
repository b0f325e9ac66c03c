gearsim_add_library(gearsim_run
  SOURCES limit_cycle.cc metrics.cc picture_module.cc recorder.cc run_outputs.cc run_scenario.cc simulator.cc
          video_export.cc
  DEPS gearsim_core gearsim_controllers gearsim_models gearsim_scenario yaml-cpp fmt::fmt
       nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# The renderer is a module opened on demand (sim/run/picture_module.h); whatever links this
# library can draw, so it is built first, and its path is the fallback where the executable's
# folder has none.
add_dependencies(gearsim_run gearsim_pictures gearsim_pictures_egl)
file(RELATIVE_PATH GEARSIM_PICTURES_FROM_BIN ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/gearsim)
set_source_files_properties(picture_module.cc PROPERTIES COMPILE_DEFINITIONS
  "GEARSIM_PICTURES_DIR=\"$<TARGET_FILE_DIR:gearsim_pictures>\";GEARSIM_PICTURES_FROM_BIN=\"${GEARSIM_PICTURES_FROM_BIN}\"")
