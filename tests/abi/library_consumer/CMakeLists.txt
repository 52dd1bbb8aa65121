# A program using pdrnav as a library, built against an installed prefix only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pdrnav prefix> && cmake --build build
# Not part of the pdrnav build; tests/abi/out_of_tree.cmake (abi.library_consumer) builds it.
cmake_minimum_required(VERSION 3.25)
project(pdrnav_library_consumer LANGUAGES CXX)

find_package(pdrnav 0.11 REQUIRED)

add_executable(footfalls footfalls.cpp)
target_link_libraries(footfalls PRIVATE pdrnav::pdrnav)
# The installed configurations (share/pdrnav/config), where the program finds its config.
target_compile_definitions(footfalls PRIVATE PDRNAV_CONFIG_DIR="${pdrnav_CONFIG_DIR}")

# Optional: a folder of sources each including one installed header (the test writes them),
# compiled to prove every header stands on its own.
if(PDRNAV_HEADER_CHECK_DIR)
  file(GLOB header_checks ${PDRNAV_HEADER_CHECK_DIR}/*.cpp)
  add_library(header_check OBJECT ${header_checks})
  target_link_libraries(header_check PRIVATE pdrnav::pdrnav)
endif()
