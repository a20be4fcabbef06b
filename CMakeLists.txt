cmake_minimum_required(VERSION 3.25)
project(explora VERSION 0.1.0 LANGUAGES C CXX)

# options that matter only when explora is the top-level project
option(EXPLORA_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(EXPLORA_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(EXPLORA_WARNINGS_AS_ERRORS "Treat compiler warnings in our code as errors" OFF)
option(EXPLORA_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EXPLORA_FUZZ "Also build the libFuzzer targets of fuzz/ (clang only)" OFF)
option(EXPLORA_PYTHON "Build the Python module (python/, docs/python.md; needs pybind11-dev, python3-dev)" ON)

# static and object libraries compile without waiting for the libraries they use (docs/benchmarks.md,
# "The build"): only executables and shared objects need those built, to link
set(CMAKE_OPTIMIZE_DEPENDENCIES ON)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# assertions stay on in RelWithDebInfo and Release (CMake adds -DNDEBUG there by default);
# Release is RelWithDebInfo's code without the debug info (a third less compile time)
foreach(type RELWITHDEBINFO RELEASE)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_${type} "${CMAKE_CXX_FLAGS_${type}}")
  string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_${type} "${CMAKE_CXX_FLAGS_${type}}")
endforeach()

# the sanitizers go on every target, the tests' too, through the global flags (the install test
# hands them to the examples it builds); any report aborts the program (no recovery)
if(EXPLORA_SANITIZE)
  set(EXPLORA_SANITIZER_FLAGS "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer")
  foreach(var CMAKE_C_FLAGS CMAKE_CXX_FLAGS CMAKE_EXE_LINKER_FLAGS CMAKE_SHARED_LINKER_FLAGS)
    set(${var} "${${var}} ${EXPLORA_SANITIZER_FLAGS}")
  endforeach()
endif()
if(EXPLORA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EXPLORA_FUZZ=ON needs clang (libFuzzer); this is ${CMAKE_CXX_COMPILER_ID}: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT EXPLORA_SANITIZE)
    message(FATAL_ERROR "EXPLORA_FUZZ=ON needs EXPLORA_SANITIZE=ON (its runtime serves the coverage hooks of the other targets)")
  endif()
  # coverage instrumentation on the fuzz targets and on the engine sources that read the fuzzed
  # formats (engine/CMakeLists.txt lists them); only the fuzz targets link libFuzzer's main. The
  # simulation runs uninstrumented: a coverage hook on every comparison of the grid, the planners
  # and Eigen made the sanitized suite several times slower for no use outside the fuzzers
  set(EXPLORA_FUZZ_COVERAGE -fsanitize=fuzzer-no-link)
endif()

# LLVM's linker links the hundred-odd test executables about four times faster than ld.bfd
# (docs/benchmarks.md, "The test command"); g++ and clang both take it
find_program(EXPLORA_LLD ld.lld)
if(EXPLORA_LLD)
  add_link_options(-fuse-ld=lld)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# the warning and floating-point policy of our own targets
add_library(explora_options INTERFACE)
target_compile_options(explora_options INTERFACE
  -Wall -Wextra -Wpedantic -ffp-contract=off -fno-fast-math
  # in a unity batch each .cpp is an included file, where g++ takes a class holding a type of the
  # file's anonymous namespace for a header's mistake; it is not one here
  $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>
  $<$<BOOL:${EXPLORA_WARNINGS_AS_ERRORS}>:-Werror>)

add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(cli)
if(EXPLORA_PYTHON)
  # Debian's own interpreter: its python3-numpy / -pandas are the ones installed, whatever else
  # (pyenv, a venv) comes first on PATH
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "the Python module needs pybind11-dev and python3-dev (tools/install-deps.sh installs them); "
                        "configure with -DEXPLORA_PYTHON=OFF to build without it")
  endif()
  set(EXPLORA_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python)
  add_subdirectory(python)
endif()

# cmake --install: headers, libraries, the CLI and a package config for find_package(explora)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(explora_engine PROPERTIES EXPORT_NAME engine)
set_target_properties(explora_render PROPERTIES EXPORT_NAME render)
set_target_properties(explora_report PROPERTIES EXPORT_NAME report)
set_target_properties(explora_options PROPERTIES EXPORT_NAME options)
install(TARGETS explora_engine explora_render explora_report explora_options EXPORT explora-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS explora RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY engine/include/ render/include/ report/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(EXPLORA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/explora)
install(EXPORT explora-targets NAMESPACE explora:: DESTINATION ${EXPLORA_CMAKE_DIR})
configure_package_config_file(cmake/explora-config.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/explora-config.cmake
  INSTALL_DESTINATION ${EXPLORA_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/explora-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/explora-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/explora-config-version.cmake
  DESTINATION ${EXPLORA_CMAKE_DIR})

if(EXPLORA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
if(EXPLORA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
