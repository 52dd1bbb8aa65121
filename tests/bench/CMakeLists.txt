find_package(benchmark REQUIRED)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER sources EXCLUDE REGEX "/live_bench\\.cpp$")  # a program of its own (below)
if(sources)
  add_executable(pdrnav_bench ${sources})
  target_link_libraries(pdrnav_bench PRIVATE pdrnav::framework pdrnav::magnetometer benchmark::benchmark)
  target_compile_definitions(pdrnav_bench PRIVATE PDRNAV_TEST_DATA_DIR="${PDRNAV_TEST_DATA_DIR}"
    PDRNAV_CONFIG_DIR="${PDRNAV_CONFIG_DIR}")
  # `cmake --build build --target bench` runs it.
  add_custom_target(bench COMMAND pdrnav_bench --benchmark_min_time=0.5 DEPENDS pdrnav_bench USES_TERMINAL)
endif()
# The live node's benchmark (docs/benchmarks.md, "Live node"): a program that runs `pdrnav live` as
# a process, so not Google Benchmark. The smoke test only checks it runs and no sample is lost.
if(TARGET pdrnav_live)
  add_executable(pdrnav_live_bench ${CMAKE_CURRENT_SOURCE_DIR}/live_bench.cpp)
  target_link_libraries(pdrnav_live_bench PRIVATE pdrnav::live)
  target_include_directories(pdrnav_live_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_compile_definitions(pdrnav_live_bench PRIVATE PDRNAV_TEST_DATA_DIR="${PDRNAV_TEST_DATA_DIR}"
    PDRNAV_CONFIG_DIR="${PDRNAV_CONFIG_DIR}" PDRNAV_CLI="$<TARGET_FILE:pdrnav>")
  add_dependencies(pdrnav_live_bench pdrnav)
  add_test(NAME bench.live_smoke COMMAND pdrnav_live_bench throughput --walkers 5 --seconds 3 --domain 230)
  set_tests_properties(bench.live_smoke PROPERTIES LABELS bench TIMEOUT 120)
endif()
