# The browser console (docs/console.md): HTTP + Server-Sent Events with cpp-httplib, the page
# embedded in the library, Leaflet served from Debian's libjs-leaflet at run time. A library
# of its own, above the live layer.
# Debian builds cpp-httplib as a library (libcpp-httplib0.11) with OpenSSL, zlib and brotli
# support: its pkg-config file gives the matching defines, without which the classes' layout
# differs from the library's.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib>=0.11)
find_package(yaml-cpp REQUIRED)

set(PDRNAV_PAGE_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/page/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/page/console.js
  ${CMAKE_CURRENT_SOURCE_DIR}/page/console.css)
set(PDRNAV_PAGE_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/pdrnav_web_assets.cpp)
add_custom_command(
  OUTPUT ${PDRNAV_PAGE_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DOUT=${PDRNAV_PAGE_SOURCE} "-DFILES=${PDRNAV_PAGE_FILES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS ${PDRNAV_PAGE_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  COMMENT "Embedding the browser console's page"
  VERBATIM)

add_library(pdrnav_web STATIC src/console_command.cpp src/team_feed.cpp src/web_console.cpp ${PDRNAV_PAGE_SOURCE})
add_library(pdrnav::web ALIAS pdrnav_web)
target_include_directories(pdrnav_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pdrnav_web PUBLIC pdrnav_live PRIVATE PkgConfig::HTTPLIB yaml-cpp Threads::Threads)
