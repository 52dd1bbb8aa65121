# The magnetometer module: its estimation code as a static library, and the plugin.
#  - calibration (paper sections 2.1 and 3, Eqs. 1-15): plane fit, robust tilted-ellipse fit,
#    the calibration value type and its acceptance gates;
#  - disturbance detection (section 4.1) and the heading Kalman filter (4.2, Eqs. 16-22).
# A static, PIC, hidden-visibility library so the plugin .so can link it (and Ceres, a static
# archive) privately and export only its entry point; the tests and `pdrnav calibrate` link
# it directly.
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)

add_library(pdrnav_magnetometer STATIC
  src/plane_fit.cpp
  src/ellipse_fit.cpp
  src/magnetometer_calibration.cpp
  src/calibration_gates.cpp
  src/disturbance_detector.cpp
  src/heading_filter.cpp
  src/calibration_store.cpp
  src/calibration_turn_detector.cpp
  src/magnetometer_heading_module.cpp
  src/levelling_offset.cpp
  # The one framework helper it needs (file content quoted in messages), compiled in: the
  # plugin links no framework library.
  ${PROJECT_SOURCE_DIR}/framework/src/common/printable.cpp)
add_library(pdrnav::magnetometer ALIAS pdrnav_magnetometer)
target_include_directories(pdrnav_magnetometer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/framework/include)
target_link_libraries(pdrnav_magnetometer PUBLIC Eigen3::Eigen pdrnav::sdk PRIVATE Ceres::ceres yaml-cpp ZLIB::ZLIB)
set_target_properties(pdrnav_magnetometer PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

# The plugin: ABI glue only (src/magnetometer_plugin.cpp); the module above is linked in
# privately, so the .so exports nothing but its entry point.
pdrnav_add_plugin(pdrnav_magnetometer_plugin src/magnetometer_plugin.cpp OUTPUT_DIRECTORY ${PDRNAV_BUILD_PLUGIN_DIR})
set_target_properties(pdrnav_magnetometer_plugin PROPERTIES OUTPUT_NAME pdrnav_magnetometer)
target_link_libraries(pdrnav_magnetometer_plugin PRIVATE pdrnav::magnetometer)
install(TARGETS pdrnav_magnetometer_plugin LIBRARY DESTINATION ${PDRNAV_INSTALL_PLUGIN_DIR})
