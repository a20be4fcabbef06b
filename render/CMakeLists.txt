file(GLOB EXPLORA_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(explora_render ${EXPLORA_RENDER_SOURCES})
add_library(explora::render ALIAS explora_render)
# unity batches of 8 files: the Cairo, Eigen, fmt and json code they share is generated once per
# batch (docs/benchmarks.md, "The build")
set_target_properties(explora_render PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# linked into the Python module as well as into programs
set_target_properties(explora_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(explora_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# EGL (surfaceless) beside OSMesa: both come from Mesa (libegl-dev, libosmesa6-dev); gl* entry
# points are fetched at run time from the chosen backend, so libGL itself is not linked
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
target_link_libraries(explora_render PUBLIC explora::engine PkgConfig::CAIRO
  PRIVATE explora_options PkgConfig::OSMESA PkgConfig::EGL fmt::fmt)

# the viewer page's HTML, script and style, compiled in (render/viewer/, docs/viewer.md)
set(EXPLORA_VIEWER_ASSETS
  page_html=${CMAKE_CURRENT_SOURCE_DIR}/viewer/page.html
  viewer_js=${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js
  viewer_css=${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.css)
set(EXPLORA_VIEWER_ASSET_FILES ${EXPLORA_VIEWER_ASSETS})
list(TRANSFORM EXPLORA_VIEWER_ASSET_FILES REPLACE "^[^=]*=" "")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp "-DASSETS=${EXPLORA_VIEWER_ASSETS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${EXPLORA_VIEWER_ASSET_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the viewer page assets" VERBATIM)
# an object library of its own, its object put into the render library: a library with a generated
# source keeps the targets that use it waiting for it (CMAKE_OPTIMIZE_DEPENDENCIES)
add_library(explora_viewer_assets OBJECT ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
target_include_directories(explora_viewer_assets PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(explora_viewer_assets PROPERTIES POSITION_INDEPENDENT_CODE ON)
# one long literal per asset, by design
target_compile_options(explora_viewer_assets PRIVATE -Wno-overlength-strings)
target_sources(explora_render PRIVATE $<TARGET_OBJECTS:explora_viewer_assets>)
target_include_directories(explora_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
