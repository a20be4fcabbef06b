file(GLOB EXPLORA_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(explora_render ${EXPLORA_RENDER_SOURCES})
add_library(explora::render ALIAS explora_render)
target_include_directories(explora_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# EGL (surfaceless) beside OSMesa: both come from Mesa (libegl-dev, libosmesa6-dev); gl* entry
# points are fetched at run time from the chosen backend, so libGL itself is not linked
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
target_link_libraries(explora_render PUBLIC explora::engine PkgConfig::CAIRO
  PRIVATE explora_options PkgConfig::OSMESA PkgConfig::EGL fmt::fmt)
