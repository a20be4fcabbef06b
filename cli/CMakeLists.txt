file(GLOB EXPLORA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# the commands' files as an object library: unlike an executable's, its files need no library
# built before they compile (CMAKE_OPTIMIZE_DEPENDENCIES), so they compile beside the engine
add_library(explora_cli OBJECT ${EXPLORA_CLI_SOURCES})
target_link_libraries(explora_cli PUBLIC explora::engine explora::render explora::report explora_options CLI11::CLI11 fmt::fmt)
# CLI11, fmt and json are most of each command's compile time
target_precompile_headers(explora_cli PRIVATE <CLI/CLI.hpp> <fmt/format.h> <nlohmann/json.hpp> <explora/trial.h> <explora/store.h>)
# the commands' files in two unity batches: CLI11, fmt and json code is generated once per batch
# instead of once per file (docs/benchmarks.md, "The build")
set_target_properties(explora_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
add_executable(explora)
target_link_libraries(explora PRIVATE explora_cli)
