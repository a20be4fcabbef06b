file(GLOB EXPLORA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${EXPLORA_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE explora::engine explora::render explora::report explora_options benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE EXPLORA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # the engine's private headers, for benchmarks of its internals (as the tests do)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
endforeach()

# One small case of each SLAM step benchmark runs in the test suite, so that a benchmark whose
# scene stops fitting the back ends (every observation unmatched, or a failed filter) fails a
# test instead of printing figures of nothing. It checks what was computed, not how fast.
if(EXPLORA_BUILD_TESTS)
  foreach(case "ekf_bench;^BM_EkfStep/M:100/N:5/nn:1$" "pf_bench;^BM_PfStep/P:50/M:100/N:5/ml:1$")
    list(GET case 0 name)
    list(GET case 1 filter)
    add_test(NAME ${name}_smoke
      COMMAND sh -c "out=$($<TARGET_FILE:${name}> --benchmark_filter='${filter}' --benchmark_min_time=0.01) && echo \"$out\" && echo \"$out\" | grep -q 'landmarks=100 matched=50'")
  endforeach()
endif()
