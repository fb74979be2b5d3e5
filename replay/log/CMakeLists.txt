# Teleop logs: the log model, native formats, importers, the timeline and the
# synthetic operator.
add_library(egotwin_log
  aria_mps_importer.cc
  assets.cc
  calibration_poses.cc
  csv_reader.cc
  egodex_importer.cc
  importer_common.cc
  importers.cc
  isolated_read.cc
  jsonl_reader.cc
  keypoints_csv_importer.cc
  log_input.cc
  log_io.cc
  log_reader.cc
  log_writer.cc
  manus_csv_importer.cc
  mcap_reader.cc
  npy_importer.cc
  npy_reader.cc
  pose_csv_importer.cc
  ros_message.cc
  rosbag.cc
  rosbag_importer.cc
  topic_map.cc
  synthetic_hands.cc
  synthetic_operator.cc
  synthetic_scenarios.cc
  synthetic_script.cc
  timeline.cc
)
target_link_libraries(egotwin_log
  PUBLIC egotwin_twin egotwin_retarget nlohmann_json::nlohmann_json)
# HDF5's C library reads EgoDex episodes (egodex_importer.cc); its headers stay
# private. Through pkg-config: FindHDF5's C component try-compiles a .c file,
# which a CXX-only project cannot.
pkg_check_modules(LIBHDF5 REQUIRED IMPORTED_TARGET hdf5)
target_link_libraries(egotwin_log PRIVATE PkgConfig::LIBHDF5)
target_compile_definitions(egotwin_log PRIVATE
  EGOTWIN_SOURCE_ASSETS="${EGOTWIN_SOURCE_ASSETS}"
  EGOTWIN_INSTALL_ASSETS="${EGOTWIN_INSTALL_ASSETS}")
# zlib inflates the deflated members of .npz archives (npy_reader.cc).
find_package(ZLIB REQUIRED)
target_link_libraries(egotwin_log PRIVATE ZLIB::ZLIB)
# ROS 2 bags (rosbag.cc): SQLite reads .db3 files, zstd and lz4 inflate
# compressed MCAP chunks and rosbag2's compressed messages and files.
pkg_check_modules(BAGLIBS REQUIRED IMPORTED_TARGET sqlite3 libzstd liblz4)
target_link_libraries(egotwin_log PRIVATE PkgConfig::BAGLIBS yaml-cpp)
