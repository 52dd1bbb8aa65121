# Heuristic drift elimination (docs/hde.md): Borenstein & Ojeda's HDE (dominant directions of a
# building) and Borenstein, Ojeda & Kwanmuang's HDR (the straight path itself, for tunnels),
# as a Kalman filter on [correction, drift rate] with Jimenez et al.'s gating.
#  - straight-leg detection (stride directions, curvature fit), dominant directions (given or
#    learned), the filter and the eliminator that ties them together;
# a static, PIC, hidden-visibility library (the tests link it directly), and the plugin.
add_library(pdrnav_hde STATIC
  src/drift_filter.cpp
  src/straight_leg_detector.cpp
  src/dominant_directions.cpp
  src/heading_drift_eliminator.cpp
  src/magnetic_noise_estimate.cpp)
add_library(pdrnav::hde ALIAS pdrnav_hde)
target_include_directories(pdrnav_hde PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pdrnav_hde PUBLIC Eigen3::Eigen pdrnav::sdk)
set_target_properties(pdrnav_hde PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

# The plugin: ABI glue only (src/hde_plugin.cpp), the library linked in privately.
pdrnav_add_plugin(pdrnav_hde_plugin src/hde_plugin.cpp OUTPUT_DIRECTORY ${PDRNAV_BUILD_PLUGIN_DIR})
set_target_properties(pdrnav_hde_plugin PROPERTIES OUTPUT_NAME pdrnav_hde)
target_link_libraries(pdrnav_hde_plugin PRIVATE pdrnav::hde)
install(TARGETS pdrnav_hde_plugin LIBRARY DESTINATION ${PDRNAV_INSTALL_PLUGIN_DIR})
