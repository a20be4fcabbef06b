include(GoogleTest)
# one test executable per unit, mirroring the sources: tests/engine/foo_test.cpp tests engine/src/foo.cpp
function(explora_add_test source)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE explora::engine explora::render explora::report explora_options
    GTest::gtest_main GTest::gmock SQLite::SQLite3 ZLIB::ZLIB PkgConfig::CAIRO)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
  target_compile_definitions(${name} PRIVATE
    EXPLORA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EXPLORA_BUILD_DIR="${PROJECT_BINARY_DIR}"
    EXPLORA_BINARY="$<TARGET_FILE:explora>"
    # for the builds a test starts itself (the install test): the same compiler and sanitizers
    EXPLORA_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
    EXPLORA_SANITIZER_FLAGS="${EXPLORA_SANITIZER_FLAGS}")
  add_dependencies(${name} explora)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
file(GLOB_RECURSE EXPLORA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${EXPLORA_TEST_SOURCES})
  explora_add_test(${source})
endforeach()
