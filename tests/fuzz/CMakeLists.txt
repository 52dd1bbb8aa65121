# libFuzzer harnesses: one executable per tests/fuzz/fuzz_<name>.cpp, built only with
# PDRNAV_BUILD_FUZZERS (the `fuzz` preset: clang-14, the whole tree compiled with
# -fsanitize=fuzzer-no-link,address,undefined). Run them with tools/fuzz.sh; seeds are in
# corpus/<name>/, dictionaries in dict/, saved findings in regressions/<name>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PDRNAV_BUILD_FUZZERS needs clang (libFuzzer): use the `fuzz` preset")
endif()

file(GLOB harnesses CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
add_custom_target(pdrnav_fuzzers)
foreach(source IN LISTS harnesses)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pdrnav::framework)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE PDRNAV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  # Into build-fuzz/bin/fuzz/, apart from the CLI.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/fuzz)
  add_dependencies(pdrnav_fuzzers ${name})
endforeach()
# The calibration file lives in the magnetometer module's library.
target_link_libraries(fuzz_mag_calibration PRIVATE pdrnav::magnetometer)
# The live layer's wire types and checks (Fast DDS), the browser console's parts (its POINTs
# and its command parsing).
target_link_libraries(fuzz_live_messages PRIVATE pdrnav::live pdrnav::web)
target_link_libraries(fuzz_console_command PRIVATE pdrnav::web)
