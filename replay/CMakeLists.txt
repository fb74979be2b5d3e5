add_library(egotwin_replay
  assets.cc
  audit_report.cc
  chart.cc
  commands.cc
  importers.cc
  inspect.cc
  jobs.cc
  log_input.cc
  log_io.cc
  map_sample.cc
  output_files.cc
  parquet_writer.cc
  replay_engine.cc
  replay_report.cc
  robot_loading.cc
  server.cc
  stream_session.cc
  synthetic_operator.cc
  timeline.cc
)
target_link_libraries(egotwin_replay
  PUBLIC egotwin_twin egotwin_retarget egotwin_render nlohmann_json::nlohmann_json)
# Rendering a replay needs the GL renderer (render/CMakeLists.txt).
if(EGOTWIN_WITH_EGL)
  target_sources(egotwin_replay PRIVATE render_job.cc dataset_export.cc)
endif()
# HDF5's C library reads EgoDex episodes (replay/importers.cc); its headers stay
# private. Through pkg-config: FindHDF5's C component try-compiles a .c file,
# which a CXX-only project cannot.
pkg_check_modules(LIBHDF5 REQUIRED IMPORTED_TARGET hdf5)
target_link_libraries(egotwin_replay PRIVATE PkgConfig::LIBHDF5)
# CivetWeb serves HTTP and the WebSocket stream (replay/server.cc).
# Found by hand: Debian's civetweb-config.cmake also wants the civetweb
# program, which libcivetweb-dev does not install.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)
target_include_directories(egotwin_replay PRIVATE ${CIVETWEB_INCLUDE_DIR})
target_link_libraries(egotwin_replay PRIVATE ${CIVETWEB_LIBRARY} ${CMAKE_DL_LIBS})
find_package(Threads REQUIRED)
target_link_libraries(egotwin_replay PUBLIC Threads::Threads)
# libpng writes the audit's charts (replay/chart.cc).
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
target_link_libraries(egotwin_replay PRIVATE PkgConfig::LIBPNG)
target_compile_definitions(egotwin_replay PRIVATE
  EGOTWIN_SOURCE_ASSETS="${EGOTWIN_SOURCE_ASSETS}"
  EGOTWIN_INSTALL_ASSETS="${EGOTWIN_INSTALL_ASSETS}")

add_executable(egotwin main.cc)
target_link_libraries(egotwin PRIVATE egotwin_replay CLI11::CLI11)
set_target_properties(egotwin PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS egotwin RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
