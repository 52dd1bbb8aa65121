find_package(GTest REQUIRED)
include(GoogleTest)

# Tests find their bundled data (with its license files) here; never in ../shared.
set(PDRNAV_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(PDRNAV_CONFIG_DIR ${PROJECT_SOURCE_DIR}/config)

function(pdrnav_test_binary name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(pdrnav_${name}_tests ${sources})
  target_link_libraries(pdrnav_${name}_tests PRIVATE pdrnav::framework GTest::gtest_main)
  target_compile_definitions(pdrnav_${name}_tests PRIVATE
    PDRNAV_TEST_DATA_DIR="${PDRNAV_TEST_DATA_DIR}"
    PDRNAV_CONFIG_DIR="${PDRNAV_CONFIG_DIR}"
    PDRNAV_CLI="$<TARGET_FILE:pdrnav>")
  add_dependencies(pdrnav_${name}_tests pdrnav)
  gtest_discover_tests(pdrnav_${name}_tests TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endfunction()

pdrnav_test_binary(unit)
pdrnav_test_binary(integration)

if(PDRNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
