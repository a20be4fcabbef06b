include(GoogleTest)
# The test files mirror the sources (tests/engine/foo_test.cpp tests engine/src/foo.cpp); they are
# linked into one executable per module (engine_tests, cli_tests, render_tests, report_tests) and
# compiled in unity batches, which halves their compile time (gtest, Eigen and json instantiated
# once per batch, not once per file; docs/benchmarks.md "The build"). So a test file's helpers
# must not share a name with another's of its module: shared ones live in tests/support/.
# ctest still runs each test on its own (gtest_discover_tests), under the same names.
function(explora_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE explora::engine explora::render explora::report explora_options
    GTest::gtest_main GTest::gmock SQLite::SQLite3 ZLIB::ZLIB PkgConfig::CAIRO)
  # engine/src for the internal headers a unit test needs, tests/ for support/
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    EXPLORA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EXPLORA_BUILD_DIR="${PROJECT_BINARY_DIR}"
    EXPLORA_BINARY="$<TARGET_FILE:explora>"
    # for the builds a test starts itself (the install test): the same compiler and sanitizers
    EXPLORA_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
    EXPLORA_SANITIZER_FLAGS="${EXPLORA_SANITIZER_FLAGS}")
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  add_dependencies(${name} explora)
  # one precompiled header for every test (same flags): gtest, json and Eigen dominate their parse
  if(NOT EXPLORA_TEST_PCH_OWNER)
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <gmock/gmock.h> <nlohmann/json.hpp> <Eigen/Core>
      <filesystem> <fstream> <map> <string> <vector> <explora/trial.h> <explora/store.h>)
    set(EXPLORA_TEST_PCH_OWNER ${name} PARENT_SCOPE)
  else()
    target_precompile_headers(${name} REUSE_FROM ${EXPLORA_TEST_PCH_OWNER})
  endif()
  set(properties TIMEOUT 600)
  if(EXPLORA_SANITIZE AND name STREQUAL "gl_view_test")
    # Mesa's EGL driver leaks inside a module it unloads, where no suppression can name it;
    # AddressSanitizer still checks every access of these tests (so they have their own executable)
    list(APPEND properties ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:strict_string_checks=1")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()
# ctest starts the longest tests first when it knows their times, from its own record of the last
# run (Testing/Temporary/CTestCostData.txt); a fresh build has none, and a five-minute test
# started last keeps the suite waiting on one core. So a fresh build starts from the times in
# ctest_costs.txt (seconds, sanitized build, a fresh clone at 57a5854), in ctest's own format;
# each later run folds its own times into it
set(EXPLORA_CTEST_COSTS ${PROJECT_BINARY_DIR}/Testing/Temporary/CTestCostData.txt)
if(NOT EXISTS ${EXPLORA_CTEST_COSTS})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/ctest_costs.txt ${EXPLORA_CTEST_COSTS} COPYONLY)
endif()

foreach(module engine cli render report examples)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(module STREQUAL "render")
    list(FILTER sources EXCLUDE REGEX "/gl_view_test\\.cpp$")
    explora_add_test(gl_view_test ${CMAKE_CURRENT_SOURCE_DIR}/render/gl_view_test.cpp)
  endif()
  explora_add_test(${module}_tests ${sources})
endforeach()

# the viewer page in a real browser: Debian's Chromium driven by playwright-core (node, npm; no
# browser download). The fixture installs tools/viewer-test/node_modules from its lock file when
# it is missing; without node, npm or Chromium the test fails and says what to install.
find_program(EXPLORA_NODE node)
find_program(EXPLORA_NPM npm)
find_program(EXPLORA_CHROMIUM NAMES chromium chromium-browser)
set(EXPLORA_VIEWER_TEST_DIR ${PROJECT_SOURCE_DIR}/tools/viewer-test)
if(EXPLORA_NODE AND EXPLORA_NPM AND EXPLORA_CHROMIUM)
  add_test(NAME viewer_npm_ci
    COMMAND sh -c "test -d node_modules/playwright-core || ${EXPLORA_NPM} ci --no-audit --no-fund"
    WORKING_DIRECTORY ${EXPLORA_VIEWER_TEST_DIR})
  set_tests_properties(viewer_npm_ci PROPERTIES FIXTURES_SETUP viewer_node TIMEOUT 300)
  add_test(NAME viewer_browser
    COMMAND ${EXPLORA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_browser_test.mjs
            --explora $<TARGET_FILE:explora> --workdir ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser --chromium ${EXPLORA_CHROMIUM})
  # 7.5 min measured at load 11 on the 2-core VM (never measured quiet): room for a busy CI
  set_tests_properties(viewer_browser PROPERTIES FIXTURES_REQUIRED viewer_node TIMEOUT 1500)
else()
  add_test(NAME viewer_browser COMMAND sh -c "echo 'viewer_browser needs node, npm and chromium (found: node=${EXPLORA_NODE} npm=${EXPLORA_NPM} chromium=${EXPLORA_CHROMIUM}); run tools/install-deps.sh' >&2; exit 1")
endif()

# the Python module's tests (tests/python, pytest), one ctest test per file. In the sanitized
# build the interpreter is not instrumented: ASan's runtime is preloaded so that the module's
# instrumented code finds it, and leak checking is off (the interpreter keeps its objects at exit)
if(TARGET explora_python)
  set(EXPLORA_PYTEST_ENV "PYTHONPATH=${EXPLORA_PYTHON_BUILD_DIR}" "EXPLORA_CLI=$<TARGET_FILE:explora>"
    "EXPLORA_BUILD_DIR=${CMAKE_BINARY_DIR}")
  if(EXPLORA_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
                    OUTPUT_VARIABLE EXPLORA_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND EXPLORA_PYTEST_ENV "LD_PRELOAD=${EXPLORA_ASAN_RUNTIME}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  file(GLOB EXPLORA_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file ${EXPLORA_PYTEST_FILES})
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${EXPLORA_PYTEST_ENV}" TIMEOUT 900)
  endforeach()
endif()
