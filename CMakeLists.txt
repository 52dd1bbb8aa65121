cmake_minimum_required(VERSION 3.25)
project(pdrnav VERSION 0.11.5 DESCRIPTION "Foot-mounted pedestrian dead reckoning framework" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Everything runnable lands in build/bin, libraries in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(PDRNAV_BUILD_TESTS "Build the test suite" ON)
option(PDRNAV_BUILD_BENCHMARKS "Build the benchmarks" ON)
# libFuzzer harnesses (tests/fuzz); clang only, see the `fuzz` preset and tools/fuzz.sh.
option(PDRNAV_BUILD_FUZZERS "Build the libFuzzer targets" OFF)
# The `pdrnav` Python module (python/, docs/python.md): Debian's python3, pybind11, NumPy.
option(PDRNAV_BUILD_PYTHON "Build the Python module" ON)

add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
# XML for the map exports (KML, GPX): Debian libtinyxml2-dev, a config package.
find_package(tinyxml2 REQUIRED)
find_package(Threads REQUIRED)
# GeographicLib ships only a find module on Debian (variables, no target): wrap it here, at
# the top, so the (static) framework's link dependency resolves in every subdirectory.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib INTERFACE IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${GeographicLib_LIBRARIES}")
endif()

include(GNUInstallDirs)

# Heading-aiding plugins: built into the build tree's plugin dir (found by a pdrnav run from
# the build tree) and installed into lib/pdrnav/plugins.
set(PDRNAV_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/pdrnav/plugins)
set(PDRNAV_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/pdrnav/plugins)
# ABI fixtures (deliberately broken libraries) stay out of every search path.
set(PDRNAV_BUILD_FIXTURE_DIR ${CMAKE_BINARY_DIR}/lib/pdrnav/abi-fixtures)

add_subdirectory(framework/sdk)
add_subdirectory(framework)
add_subdirectory(framework/dds)
add_subdirectory(framework/web)
add_subdirectory(tools)
add_subdirectory(plugins)

install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pdrnav/config)

if(PDRNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# After enable_testing(): python/ registers its pytest run with ctest.
if(PDRNAV_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PDRNAV_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
