file(GLOB EXPLORA_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(explora_render ${EXPLORA_RENDER_SOURCES})
add_library(explora::render ALIAS explora_render)
target_include_directories(explora_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(explora_render PUBLIC explora::engine PRIVATE explora_options PkgConfig::CAIRO PkgConfig::OSMESA fmt::fmt)
