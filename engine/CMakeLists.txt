# one .cpp per concept; the glob keeps the list in one place (re-checked at build time)
file(GLOB_RECURSE EXPLORA_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# the commit being built (explora::code_version), refreshed at every build
set(EXPLORA_CODE_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/code_version.cpp)
add_custom_target(explora_code_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${EXPLORA_CODE_VERSION_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/code_version.cmake
  BYPRODUCTS ${EXPLORA_CODE_VERSION_CPP}
  COMMENT "explora code version from git")
# an object library of its own, its object put into the engine: a library with a generated source
# keeps every target that uses it waiting for it (CMAKE_OPTIMIZE_DEPENDENCIES), so the engine has none
# and the libraries and the command above it compile beside it
add_library(explora_code_version OBJECT ${EXPLORA_CODE_VERSION_CPP})
add_dependencies(explora_code_version explora_code_version_source)
target_include_directories(explora_code_version PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(explora_code_version PRIVATE EXPLORA_VERSION="${PROJECT_VERSION}")
set_target_properties(explora_code_version PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(explora_engine ${EXPLORA_ENGINE_SOURCES} $<TARGET_OBJECTS:explora_code_version>)
add_library(explora::engine ALIAS explora_engine)
target_include_directories(explora_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(explora_engine
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE explora_options yaml-cpp SQLite::SQLite3 fmt::fmt ZLIB::ZLIB PNG::PNG)
target_compile_definitions(explora_engine PRIVATE
  EXPLORA_VERSION="${PROJECT_VERSION}"
  EXPLORA_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
set_target_properties(explora_engine PROPERTIES OUTPUT_NAME explora_engine POSITION_INDEPENDENT_CODE ON
  UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# compiled alone: the two filters' instantiations are the longest files and build beside the batches
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/slam/joint_ekf.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/slam/particle_filter.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# the headers most engine files parse (json reaches them through config.h, planner.h and metrics.h;
# Eigen through geometry.h), parsed once (docs/benchmarks.md, "The build")
target_precompile_headers(explora_engine PRIVATE <Eigen/Core> <Eigen/Cholesky> <nlohmann/json.hpp> <fmt/format.h>
  <algorithm> <cmath> <functional> <map> <memory> <optional> <string> <vector> <explora/config.h>)
if(EXPLORA_FUZZ)
  # the readers and validators of the formats fuzz/ feeds (docs/reliability.md): the fuzzers'
  # coverage feedback comes from these. Files the trials run hot stay uninstrumented, the modules'
  # own validate() functions in them too (laser.cpp, robot.cpp, planners/...), and so do the
  # World's ray casting and collision tests (world.cpp) that the scenario fuzzer only builds
  set(EXPLORA_FUZZED_SOURCES campaign.cpp config.cpp error.cpp map_import.cpp map_world.cpp memory_budget.cpp
    ros_map.cpp scenario.cpp sqlite.cpp store/store.cpp store/readers.cpp store/recorder.cpp store/codec.cpp
    store/merge.cpp store/digest.cpp)
  list(TRANSFORM EXPLORA_FUZZED_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/src/)
  # their own flags: the engine's precompiled header, built without them, does not fit
  set_source_files_properties(${EXPLORA_FUZZED_SOURCES}
    PROPERTIES COMPILE_OPTIONS "${EXPLORA_FUZZ_COVERAGE}" SKIP_PRECOMPILE_HEADERS ON SKIP_UNITY_BUILD_INCLUSION ON)
endif()
