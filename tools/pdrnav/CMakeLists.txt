# The thin command-line front end: one file per subcommand, each an adapter over library calls.
file(GLOB PDRNAV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pdrnav ${PDRNAV_CLI_SOURCES})
target_link_libraries(pdrnav PRIVATE pdrnav::framework pdrnav::live pdrnav::magnetometer CLI11::CLI11)
install(TARGETS pdrnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
