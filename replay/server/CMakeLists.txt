# The headless server: HTTP jobs and the live teleop stream.
# The OpenAPI description is compiled in (GET /v1/openapi.json).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json EGOTWIN_OPENAPI_JSON)
configure_file(openapi.cc.in ${CMAKE_CURRENT_BINARY_DIR}/openapi.cc @ONLY)
add_library(egotwin_server foxglove_live.cc front_door.cc http_parse.cc http_routes.cc jobs.cc ray_backend.cc server.cc stream_session.cc
                           stream_socket.cc
                           ${CMAKE_CURRENT_BINARY_DIR}/openapi.cc)
target_link_libraries(egotwin_server PUBLIC egotwin_commands)
# CivetWeb serves HTTP and the WebSocket stream (server_impl.h, http_routes.cc,
# stream_socket.cc).
# Found by hand: Debian's civetweb-config.cmake also wants the civetweb
# program, which libcivetweb-dev does not install.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)
target_include_directories(egotwin_server PRIVATE ${CIVETWEB_INCLUDE_DIR})
target_link_libraries(egotwin_server PRIVATE ${CIVETWEB_LIBRARY} ${CMAKE_DL_LIBS})
find_package(Threads REQUIRED)
target_link_libraries(egotwin_server PUBLIC Threads::Threads)
