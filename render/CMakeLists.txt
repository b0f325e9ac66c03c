pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl opengl)
find_package(Threads REQUIRED)

# The renderer, PNG and video, with its GL calls left to one of the two back ends below: each
# links the GL library its context comes with (libOSMesa exports the GL entry points itself;
# with EGL they come from glvnd's libOpenGL), so a program links gearsim_render and exactly one
# of gearsim_gl_osmesa and gearsim_gl_egl, after it.
gearsim_add_library(gearsim_render
  SOURCES edge_filter.cc glyph_atlas.cc image.cc meshes.cc renderer.cc video_encoder.cc
  DEPS gearsim_core Eigen3::Eigen PkgConfig::LIBAV PkgConfig::FREETYPE PkgConfig::LIBPNG
       Threads::Threads)
gearsim_add_library(gearsim_gl_osmesa SOURCES osmesa_context.cc DEPS PkgConfig::OSMESA)
gearsim_add_library(gearsim_gl_egl SOURCES egl_context.cc DEPS PkgConfig::EGL)
set_target_properties(gearsim_render gearsim_gl_osmesa gearsim_gl_egl PROPERTIES
                      POSITION_INDEPENDENT_CODE ON)

# libgearsim_pictures.so (OSMesa) and libgearsim_pictures_egl.so (EGL): the renderer, PNG writer
# and video encoder behind sim/core/pictures.h, opened by a run only when it draws
# (sim/run/picture_module.cc), the one its GL back end names: gearsim itself links neither
# OSMesa, EGL, LLVM nor libav, and starts without loading them. Next to the gearsim executable.
foreach(backend osmesa egl)
  if(backend STREQUAL "osmesa")
    set(module gearsim_pictures)
  else()
    set(module gearsim_pictures_${backend})
  endif()
  add_library(${module} MODULE picture_module.cc)
  gearsim_target_defaults(${module})
  target_link_libraries(${module} PRIVATE gearsim_render gearsim_gl_${backend})
  set_target_properties(${module} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  install(TARGETS ${module} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/gearsim)
endforeach()
