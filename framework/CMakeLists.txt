# The pdrnav library: every layer of the pipeline, one folder per layer (see docs/architecture.md).
file(GLOB_RECURSE PDRNAV_FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

add_library(pdrnav_framework ${PDRNAV_FRAMEWORK_SOURCES})
add_library(pdrnav::framework ALIAS pdrnav_framework)
target_include_directories(pdrnav_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pdrnav_framework PUBLIC Eigen3::Eigen pdrnav::sdk PRIVATE yaml-cpp ZLIB::ZLIB GeographicLib::GeographicLib tinyxml2::tinyxml2 ${CMAKE_DL_LIBS})
target_compile_definitions(pdrnav_framework PUBLIC EIGEN_MPL2_ONLY)

configure_file(include/pdrnav/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/pdrnav/version.hpp @ONLY)
target_include_directories(pdrnav_framework PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
target_compile_definitions(pdrnav_framework PRIVATE
  PDRNAV_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/pdrnav/config"
  PDRNAV_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  PDRNAV_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/pdrnav/plugins"
  PDRNAV_INSTALL_LIBDIR_NAME="${CMAKE_INSTALL_LIBDIR}"
  PDRNAV_BUILD_PLUGIN_DIR="${PDRNAV_BUILD_PLUGIN_DIR}")
