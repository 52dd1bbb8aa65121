# The live layer (docs/live.md): the IDL types, generated at build time by fastddsgen 2.3
# (the generator that matches Fast DDS 2.9), and the node, replay and console parts on Fast DDS.
# A library of its own so the framework stays free of the network stack.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(PDRNAV_IDL ${CMAKE_CURRENT_SOURCE_DIR}/idl/pdrnav_live.idl)
set(PDRNAV_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/pdrnav/live/idl)
set(PDRNAV_IDL_SOURCES ${PDRNAV_IDL_OUT}/pdrnav_live.cxx ${PDRNAV_IDL_OUT}/pdrnav_livePubSubTypes.cxx)
# fastddsgen needs its -d folder to exist, and -replace, or it keeps stale files.
add_custom_command(
  OUTPUT ${PDRNAV_IDL_SOURCES} ${PDRNAV_IDL_OUT}/pdrnav_live.h ${PDRNAV_IDL_OUT}/pdrnav_livePubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PDRNAV_IDL_OUT}
  COMMAND ${FASTDDSGEN} -replace -d ${PDRNAV_IDL_OUT} ${PDRNAV_IDL}
  DEPENDS ${PDRNAV_IDL}
  COMMENT "fastddsgen: pdrnav_live.idl"
  VERBATIM)

# Generated code is not ours to keep warning-clean.
add_library(pdrnav_live_types STATIC ${PDRNAV_IDL_SOURCES})
set_source_files_properties(${PDRNAV_IDL_SOURCES} PROPERTIES COMPILE_OPTIONS "-w")
target_include_directories(pdrnav_live_types SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(pdrnav_live_types PUBLIC fastrtps fastcdr)

file(GLOB PDRNAV_LIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pdrnav_live STATIC ${PDRNAV_LIVE_SOURCES})
add_library(pdrnav::live ALIAS pdrnav_live)
target_include_directories(pdrnav_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pdrnav_live PUBLIC pdrnav_framework pdrnav_live_types Threads::Threads)
target_compile_definitions(pdrnav_live PRIVATE
  PDRNAV_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/pdrnav/config"
  PDRNAV_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
