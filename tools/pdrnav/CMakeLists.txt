# The thin command-line front end: one file per subcommand, each an adapter over library calls.
file(GLOB PDRNAV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pdrnav ${PDRNAV_CLI_SOURCES})
target_link_libraries(pdrnav PRIVATE pdrnav::framework pdrnav::live pdrnav::web pdrnav::magnetometer CLI11::CLI11)
# The installed CLI finds libpdrnav in the prefix it was installed to, wherever that is moved.
file(RELATIVE_PATH _pdrnav_bin_to_lib ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(pdrnav PROPERTIES INSTALL_RPATH "$ORIGIN/${_pdrnav_bin_to_lib}")
install(TARGETS pdrnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
