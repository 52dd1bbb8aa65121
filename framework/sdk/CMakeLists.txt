# The plugin SDK: what a plugin author compiles against (headers only) plus the CMake helper.
# Installed as the CMake package "pdrnav" (see docs/plugin-guide.md), which also exports the
# library, pdrnav::pdrnav (framework/CMakeLists.txt, docs/library.md).
add_library(pdrnav_sdk INTERFACE)
add_library(pdrnav::sdk ALIAS pdrnav_sdk)
set_target_properties(pdrnav_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(pdrnav_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The SDK header uses __VA_OPT__ and std::is_base_of_v.
target_compile_features(pdrnav_sdk INTERFACE cxx_std_20)

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/PdrnavPlugin.cmake)

# The ABI version, read from the header so there is one source of truth.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/pdrnav/sdk/plugin_abi.h _abi REGEX "#define PDRNAV_ABI_(MAJOR|MINOR) ")
string(REGEX REPLACE ".*PDRNAV_ABI_MAJOR ([0-9]+).*" "\\1" _abi_major "${_abi}")
string(REGEX REPLACE ".*PDRNAV_ABI_MINOR ([0-9]+).*" "\\1" _abi_minor "${_abi}")
set(PDRNAV_ABI_VERSION "${_abi_major}.${_abi_minor}" PARENT_SCOPE)
set(PDRNAV_ABI_VERSION "${_abi_major}.${_abi_minor}")

install(DIRECTORY include/pdrnav/sdk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pdrnav)
install(TARGETS pdrnav_sdk EXPORT pdrnavTargets)
set(PDRNAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pdrnav)
set(PDRNAV_INSTALL_CONFIG_DIR ${CMAKE_INSTALL_DATADIR}/pdrnav/config)
install(EXPORT pdrnavTargets NAMESPACE pdrnav:: DESTINATION ${PDRNAV_CMAKE_DIR})

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/pdrnavConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/pdrnavConfig.cmake
  INSTALL_DESTINATION ${PDRNAV_CMAKE_DIR}
  PATH_VARS PDRNAV_INSTALL_PLUGIN_DIR PDRNAV_INSTALL_CONFIG_DIR)
# The package version is the project's; plugins care about the ABI, checked at load time.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pdrnavConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/pdrnavConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pdrnavConfigVersion.cmake
  cmake/PdrnavPlugin.cmake
  DESTINATION ${PDRNAV_CMAKE_DIR})
