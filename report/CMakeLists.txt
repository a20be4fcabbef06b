file(GLOB EXPLORA_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(explora_report ${EXPLORA_REPORT_SOURCES})
add_library(explora::report ALIAS explora_report)
# unity batches of 8 files: the Cairo, Eigen, fmt and json code they share is generated once per
# batch (docs/benchmarks.md, "The build")
set_target_properties(explora_report PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
target_include_directories(explora_report PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# charts and the PDF are drawn with Cairo (SVG and PDF surfaces); thumbnails and the video come
# from the renderer
target_link_libraries(explora_report PUBLIC explora::engine PkgConfig::CAIRO
  PRIVATE explora::render explora_options fmt::fmt)

