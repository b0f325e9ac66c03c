pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
find_package(Threads REQUIRED)

gearsim_add_library(gearsim_render
  SOURCES glyph_atlas.cc image.cc meshes.cc osmesa_context.cc renderer.cc video_encoder.cc
  DEPS gearsim_core Eigen3::Eigen PkgConfig::OSMESA PkgConfig::LIBAV PkgConfig::FREETYPE PkgConfig::LIBPNG
       Threads::Threads)
