# A third-party heading-aiding plugin built against an installed pdrnav SDK only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pdrnav prefix> && cmake --build build
# Not part of the pdrnav build; tests/abi/out_of_tree.cmake builds it this way.
cmake_minimum_required(VERSION 3.25)
project(pdrnav_corridor_grid LANGUAGES CXX)

find_package(pdrnav REQUIRED)

# The type "corridor-grid" is found as pdrnav_corridor_grid.so.
pdrnav_add_plugin(pdrnav_corridor_grid corridor_grid.cpp)
install(TARGETS pdrnav_corridor_grid LIBRARY DESTINATION ${pdrnav_PLUGIN_DIR})
