# Fuzz targets (docs/reliability.md), one per input format: <format>_fuzz.cpp defines
# LLVMFuzzerTestOneInput. Every build links each with replay_main.cpp into <format>_fuzz_replay
# and runs it in ctest on the regression inputs of tests/fuzz/<format>/ (seeds, and every crash
# the fuzzer found, kept) and on the project's own files of that format. With EXPLORA_FUZZ=ON
# (clang) <format>_fuzz links libFuzzer as well, for tools/fuzz.sh to run for a fixed time.

# the store's seed is a database recorded by the build's own explora
set(EXPLORA_FUZZ_STORE_SEED ${CMAKE_CURRENT_BINARY_DIR}/store_seed)
add_test(NAME fuzz_seed.store
  COMMAND explora run small --robots 2 --set simulation.max_steps=6 --set recording.grid_every=2
          --db ${EXPLORA_FUZZ_STORE_SEED}/seed.db)
set_tests_properties(fuzz_seed.store PROPERTIES FIXTURES_SETUP fuzz_store_seed)
file(MAKE_DIRECTORY ${EXPLORA_FUZZ_STORE_SEED})
set(EXPLORA_FUZZ_EXTRA_scenario ${PROJECT_SOURCE_DIR}/scenarios)
set(EXPLORA_FUZZ_EXTRA_map_import ${PROJECT_SOURCE_DIR}/tests/data)
set(EXPLORA_FUZZ_EXTRA_campaign ${PROJECT_SOURCE_DIR}/campaigns)
set(EXPLORA_FUZZ_EXTRA_store ${EXPLORA_FUZZ_STORE_SEED})

file(GLOB EXPLORA_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(source ${EXPLORA_FUZZ_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" format ${name})
  set(variants ${name}_replay)
  if(EXPLORA_FUZZ)
    list(APPEND variants ${name})
  endif()
  foreach(target ${variants})
    if(target STREQUAL name)
      add_executable(${target} ${source})
      target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    else()
      add_executable(${target} ${source} replay_main.cpp)
    endif()
    target_link_libraries(${target} PRIVATE explora::engine explora_options)
    target_compile_options(${target} PRIVATE ${EXPLORA_FUZZ_COVERAGE})
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  endforeach()
  add_test(NAME fuzz_regression.${format}
    COMMAND ${name}_replay ${PROJECT_SOURCE_DIR}/tests/fuzz/${format} ${EXPLORA_FUZZ_EXTRA_${format}})
  set_tests_properties(fuzz_regression.${format} PROPERTIES TIMEOUT 300)
  if(format STREQUAL "store")
    set_tests_properties(fuzz_regression.store PROPERTIES FIXTURES_REQUIRED fuzz_store_seed)
  endif()
endforeach()
