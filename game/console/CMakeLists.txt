# game/console: the instructor's console -- an HTTP server (cpp-httplib) with the embedded
# page (web/), the channel between a running session and the server, the console's input
# device, and the API's request parsing. Knows no game: a session's state reaches it as JSON.
set(console_web_files
  ${CMAKE_CURRENT_SOURCE_DIR}/web/console.html
  ${CMAKE_CURRENT_SOURCE_DIR}/web/records.html
  ${CMAKE_CURRENT_SOURCE_DIR}/web/console.js
  ${CMAKE_CURRENT_SOURCE_DIR}/web/console.css)
set(console_web_cpp ${CMAKE_CURRENT_BINARY_DIR}/console_web.cpp)
add_custom_command(
  OUTPUT ${console_web_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${console_web_cpp} -DNAMESPACE=cave::console_web "-DFILES=${console_web_files}"
          -P ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${console_web_files} ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the console's web page"
  VERBATIM)

cave_module(console
  SOURCES
    src/console_assets.cpp
    src/console_channel.cpp
    src/console_device.cpp
    src/console_requests.cpp
    src/console_server.cpp
    src/live_backend.cpp
    ${console_web_cpp}
  PUBLIC_DEPS cave::core cave::hal
  PRIVATE_DEPS cave::records PkgConfig::httplib)
