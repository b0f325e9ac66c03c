pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
find_package(Threads REQUIRED)

gearsim_add_library(gearsim_render
  SOURCES edge_filter.cc glyph_atlas.cc image.cc meshes.cc osmesa_context.cc renderer.cc
          video_encoder.cc
  DEPS gearsim_core Eigen3::Eigen PkgConfig::OSMESA PkgConfig::LIBAV PkgConfig::FREETYPE PkgConfig::LIBPNG
       Threads::Threads)

# libgearsim_pictures.so: the renderer, PNG writer and video encoder behind sim/core/pictures.h,
# opened by a run only when it draws (sim/run/picture_module.cc): gearsim itself links neither
# OSMesa, LLVM nor libav, and starts without loading them. Next to the gearsim executable.
set_target_properties(gearsim_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(gearsim_pictures MODULE picture_module.cc)
gearsim_target_defaults(gearsim_pictures)
target_link_libraries(gearsim_pictures PRIVATE gearsim_render)
set_target_properties(gearsim_pictures PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
install(TARGETS gearsim_pictures LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/gearsim)
