find_package(benchmark REQUIRED)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(sources)
  add_executable(pdrnav_bench ${sources})
  target_link_libraries(pdrnav_bench PRIVATE pdrnav::framework pdrnav::magnetometer benchmark::benchmark)
  target_compile_definitions(pdrnav_bench PRIVATE PDRNAV_TEST_DATA_DIR="${PDRNAV_TEST_DATA_DIR}"
    PDRNAV_CONFIG_DIR="${PDRNAV_CONFIG_DIR}")
  # `cmake --build build --target bench` runs it.
  add_custom_target(bench COMMAND pdrnav_bench --benchmark_min_time=0.5 DEPENDS pdrnav_bench USES_TERMINAL)
endif()
