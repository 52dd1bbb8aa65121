find_package(GTest REQUIRED)
include(GoogleTest)

# Tests find their bundled data (with its license files) here; never in ../shared.
set(PDRNAV_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(PDRNAV_CONFIG_DIR ${PROJECT_SOURCE_DIR}/config)

# pdrnav_test_binary(NAME [PROPERTIES ...]): every tests/NAME/*.cpp in one binary; the
# properties go to each discovered test.
function(pdrnav_test_binary name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(pdrnav_${name}_tests ${sources})
  # The tests also write gzip logs and read XML exports themselves; the library keeps zlib and
  # tinyxml2 private.
  target_link_libraries(pdrnav_${name}_tests PRIVATE pdrnav::framework GTest::gtest_main ZLIB::ZLIB tinyxml2::tinyxml2)
  target_include_directories(pdrnav_${name}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
  target_compile_definitions(pdrnav_${name}_tests PRIVATE
    PDRNAV_TEST_DATA_DIR="${PDRNAV_TEST_DATA_DIR}"
    PDRNAV_CONFIG_DIR="${PDRNAV_CONFIG_DIR}"
    PDRNAV_CLI="$<TARGET_FILE:pdrnav>")
  add_dependencies(pdrnav_${name}_tests pdrnav)
  gtest_discover_tests(pdrnav_${name}_tests TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60 ${ARGN})
endfunction()

pdrnav_test_binary(unit)
# The magnetometer module's estimation library is tested as a library (test_mag_*.cpp).
if(TARGET pdrnav_unit_tests)
  target_link_libraries(pdrnav_unit_tests PRIVATE pdrnav::magnetometer)
  # Heuristic drift elimination, tested as a library (test_hde_*.cpp), and its plugin opened
  # with dlopen through the C ABI (test_hde_plugin.cpp).
  target_link_libraries(pdrnav_unit_tests PRIVATE pdrnav::hde ${CMAKE_DL_LIBS})
  target_compile_definitions(pdrnav_unit_tests PRIVATE PDRNAV_HDE_PLUGIN_FILE="$<TARGET_FILE:pdrnav_hde_plugin>")
  add_dependencies(pdrnav_unit_tests pdrnav_hde_plugin)
  # The built-in context classifier's rules (test_environment_classifier.cpp).
  target_link_libraries(pdrnav_unit_tests PRIVATE pdrnav::environment)
endif()
pdrnav_test_binary(integration)
# `pdrnav calibrate`'s output file is read back with the library.
# The magnetometer plugin runs under the CLI in test_magnetometer_module.cpp.
if(TARGET pdrnav_integration_tests)
  target_link_libraries(pdrnav_integration_tests PRIVATE pdrnav::magnetometer)
  add_dependencies(pdrnav_integration_tests pdrnav_magnetometer_plugin)
  # test_cli_plot.cpp parses the SVG of `pdrnav plot` (Debian libtinyxml2-dev).
  find_package(tinyxml2 REQUIRED)
  target_link_libraries(pdrnav_integration_tests PRIVATE tinyxml2::tinyxml2)
endif()
pdrnav_test_binary(abi)

# Plugin ABI tests: they load the test plugins and the broken fixtures from the build tree.
if(TARGET pdrnav_abi_tests)
  target_compile_definitions(pdrnav_abi_tests PRIVATE
    PDRNAV_PLUGIN_DIR="${PDRNAV_BUILD_PLUGIN_DIR}"
    PDRNAV_FIXTURE_DIR="${PDRNAV_BUILD_FIXTURE_DIR}")
  add_dependencies(pdrnav_abi_tests pdrnav_test_plugins pdrnav_environment_plugin)
endif()

# The installed SDK is enough to build a plugin out of tree, and the installed pdrnav runs it.
add_test(NAME abi.out_of_tree_example
  COMMAND ${CMAKE_COMMAND}
    -DPDRNAV_BUILD_DIR=${CMAKE_BINARY_DIR}
    -DPDRNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/out_of_tree
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DC_COMPILER=${CMAKE_C_COMPILER}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DWALK=${PDRNAV_TEST_DATA_DIR}/lord-3dm-gx5-25/SensorConnectData_32.csv.gz
    -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/out_of_tree.cmake)
set_tests_properties(abi.out_of_tree_example PROPERTIES TIMEOUT 120 LABELS "abi;out_of_tree")

# The installed library is enough to build a program on it (tests/abi/library_consumer), whose
# footfalls are the installed pdrnav's.
add_test(NAME abi.library_consumer
  COMMAND ${CMAKE_COMMAND}
    -DPDRNAV_BUILD_DIR=${CMAKE_BINARY_DIR}
    -DPDRNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/library_consumer
    -DSOVERSION=${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    # A program on a sanitized libpdrnav must be sanitized too (the runtime must load first).
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -DGENERATOR=${CMAKE_GENERATOR}
    -DWALK=${PDRNAV_TEST_DATA_DIR}/lord-3dm-gx5-25/SensorConnectData_32.csv.gz
    -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/library_consumer.cmake)
set_tests_properties(abi.library_consumer PROPERTIES TIMEOUT 300 LABELS "abi;out_of_tree")

if(PDRNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Every command of the README's "Using it" section, as written (they call build/bin/pdrnav,
# so only the default preset's build runs them).
if(CMAKE_BINARY_DIR STREQUAL "${PROJECT_SOURCE_DIR}/build")
  add_test(NAME readme.commands COMMAND bash ${PROJECT_SOURCE_DIR}/tools/readme-commands.sh)
  set_tests_properties(readme.commands PROPERTIES TIMEOUT 600 LABELS "readme" RUN_SERIAL TRUE)
endif()

# Live mode (docs/live.md): real Fast DDS between pdrnav processes on loopback, one domain id
# per test; the tests also publish and read topics themselves (pdrnav::live).
# Under ASan: Debian's libfastrtps 2.9.1 deletes its StatisticsWriterImpl through a base of
# another size (new-delete-type-mismatch, inside Fast DDS, at every participant's end), which
# ASan cannot suppress by library; only these tests, which run Fast DDS, turn that one check off.
# Each live test stops its processes itself; the timeout is a backstop against a hang.
set(PDRNAV_LIVE_TEST_PROPERTIES PROPERTIES TIMEOUT 240 LABELS live)
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  list(APPEND PDRNAV_LIVE_TEST_PROPERTIES ENVIRONMENT
    "ASAN_OPTIONS=halt_on_error=1:print_stacktrace=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:new_delete_type_mismatch=0")
endif()
pdrnav_test_binary(live ${PDRNAV_LIVE_TEST_PROPERTIES})
if(TARGET pdrnav_live_tests)
  # The browser console's server is tested here with cpp-httplib's own client.
  target_link_libraries(pdrnav_live_tests PRIVATE pdrnav::live pdrnav::web PkgConfig::HTTPLIB)
  target_compile_definitions(pdrnav_live_tests PRIVATE PDRNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(pdrnav_live_tests pdrnav_magnetometer_plugin pdrnav_hde_plugin pdrnav_environment_plugin)
endif()

# The browser console in a real browser (tests/browser, docs/console.md): Debian's Chromium
# driven by puppeteer-core from npm (tools/setup.sh test installs both, and runs npm ci).
# The processes it starts run Fast DDS: under ASan they need the live tests' options.
find_program(PDRNAV_NODE node)
find_program(PDRNAV_CHROMIUM chromium)
if(PDRNAV_NODE AND PDRNAV_CHROMIUM)
  set(browser_domain 140)
  foreach(variant IN ITEMS console console_secure)
    set(args "")
    if(variant STREQUAL "console_secure")
      set(args --secure)
    endif()
    add_test(NAME browser.${variant} COMMAND ${PDRNAV_NODE} ${PROJECT_SOURCE_DIR}/tests/browser/console_test.mjs ${args})
    set(env "PDRNAV_CLI=$<TARGET_FILE:pdrnav>" "PDRNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
            "PDRNAV_TEST_OUTPUT=${CMAKE_BINARY_DIR}/Testing/browser/${variant}" "PDRNAV_DOMAIN=${browser_domain}")
    if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
      list(APPEND env
        "ASAN_OPTIONS=halt_on_error=1:print_stacktrace=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:new_delete_type_mismatch=0")
    endif()
    set_tests_properties(browser.${variant} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300 LABELS browser)
    math(EXPR browser_domain "${browser_domain} + 1")
  endforeach()
else()
  message(STATUS "browser tests off: node or chromium not found (bash tools/setup.sh test installs them)")
endif()
