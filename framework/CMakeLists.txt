# The pdrnav library: every layer of the pipeline, one folder per layer (see docs/architecture.md).
# Shared (libpdrnav.so), installed with the headers listed below and the CMake target
# pdrnav::pdrnav (docs/library.md); the CLI, pdrnav_live, the tests and the Python module link it.
file(GLOB_RECURSE PDRNAV_FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

add_library(pdrnav_framework SHARED ${PDRNAV_FRAMEWORK_SOURCES})
add_library(pdrnav::framework ALIAS pdrnav_framework)
# The library's ABI changes with every 0.x minor: SOVERSION major.minor (docs/library.md).
# No export macro is used, so no <target>_EXPORTS define either (it would only change the
# compile line). The version script exports pdrnav's own symbols, not the Eigen, yaml-cpp and
# standard-library instantiations the sources emit.
set_target_properties(pdrnav_framework PROPERTIES
  OUTPUT_NAME pdrnav
  EXPORT_NAME pdrnav
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  DEFINE_SYMBOL ""
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pdrnav.map)
target_link_options(pdrnav_framework PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/pdrnav.map")
target_include_directories(pdrnav_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Eigen is in the public headers (core types); everything else stays behind the library.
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

# Installed headers (under include/pdrnav). The public API (docs/library.md):
set(PDRNAV_PUBLIC_HEADERS
  core/pdr_core.hpp core/imu_sample.hpp core/footfall.hpp core/navigated_sample.hpp
  core/pdr_parameters.hpp core/timestamp_guard.hpp
  pipeline/run_job.hpp pipeline/walker_navigator.hpp pipeline/run_summary.hpp
  io/sensor_profile.hpp io/sensor_profile_locator.hpp io/imu_log_reader.hpp
  config/run_config.hpp config/config_node.hpp
  aiding/heading_fusion.hpp aiding/heading_aid_loader.hpp aiding/context_manager.hpp
  track/track_point.hpp
  eval/scoring.hpp eval/ground_truth.hpp eval/track_file.hpp
  common/error.hpp)
# ... and what they include: installed so they compile, not API (they may change in any minor).
list(APPEND PDRNAV_PUBLIC_HEADERS
  aiding/context_classifier.hpp aiding/heading_aid.hpp aiding/plugin_log_sink.hpp
  common/json_writer.hpp
  core/error_state_filter.hpp core/gap_bridge.hpp core/initial_alignment.hpp core/strapdown.hpp core/zero_velocity_detector.hpp
  eval/stride_metrics.hpp
  geo/igrf_model.hpp geo/local_geodetic_frame.hpp geo/site_field.hpp
  track/mount_yaw_estimator.hpp track/track_builder.hpp)
foreach(header IN LISTS PDRNAV_PUBLIC_HEADERS)
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES include/pdrnav/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pdrnav/${dir})
endforeach()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/pdrnav/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pdrnav)
# Same export set as the SDK (framework/sdk): one package, pdrnav::sdk and pdrnav::pdrnav.
install(TARGETS pdrnav_framework EXPORT pdrnavTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
