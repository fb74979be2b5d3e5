find_package(GTest REQUIRED)
# FCL 0.7 (with libccd): the independent self-collision reference, tests and bench only.
find_package(fcl REQUIRED)
find_package(orocos_kdl REQUIRED)
find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)
include(GoogleTest)

# Vendor models for tests: EGOTWIN_VENDOR_MODELS at run time, else the
# shared/models folder beside the checkout.
get_filename_component(EGOTWIN_DEFAULT_VENDOR_MODELS "${PROJECT_SOURCE_DIR}/../shared/models" ABSOLUTE)

add_library(egotwin_test_support STATIC support/test_support.cc)
target_link_libraries(egotwin_test_support PUBLIC egotwin_server GTest::gtest)
target_include_directories(egotwin_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(egotwin_test_support PRIVATE
  EGOTWIN_DEFAULT_VENDOR_MODELS="${EGOTWIN_DEFAULT_VENDOR_MODELS}"
  EGOTWIN_SOURCE_ASSETS="${EGOTWIN_SOURCE_ASSETS}"
  EGOTWIN_BINARY="$<TARGET_FILE:egotwin>")

add_executable(egotwin_tests
  twin/urdf_loader_test.cc
  twin/urdf_writer_test.cc
  twin/robot_config_test.cc
  twin/kinematics_test.cc
  twin/kinematic_chain_test.cc
  twin/geometry_test.cc
  twin/bullet_world_test.cc
  twin/hand_contact_test.cc
  twin/collision_audit_test.cc
  twin/self_collision_fcl_test.cc
  twin/embedded_models_test.cc
  twin/human_hand_test.cc
  twin/task_scene_test.cc
  retarget/actions_test.cc
  retarget/arm_ik_test.cc
  retarget/dg5f_angles_test.cc
  retarget/fingertip_retarget_test.cc
  retarget/hand_map_test.cc
  retarget/keypoint_angles_test.cc
  retarget/one_euro_test.cc
  retarget/wrist_pose_test.cc
  retarget/xr_frames_test.cc
  render/camera_projection_test.cc
  render/camera_unprojection_test.cc
  render/scene_test.cc
  render/skeleton_overlay_test.cc
  replay/cli/cli_test.cc
  replay/cli/embedded_agreement_test.cc
  replay/cli/cli_replay_test.cc
  replay/log/log_io_test.cc
  replay/dataset/export_manifest_test.cc
  replay/dataset/parquet_writer_test.cc
  replay/dataset/feature_stats_test.cc
  replay/dataset/parquet_readback_test.cc
  replay/dataset/parquet_reader_test.cc
  replay/dataset/video_writer_test.cc
  replay/log/timeline_test.cc
  replay/log/importers_test.cc
  replay/log/egodex_importer_test.cc
  replay/log/npy_importer_test.cc
  replay/log/pose_csv_importer_test.cc
  replay/log/aria_mps_importer_test.cc
  replay/log/rosbag_test.cc
  replay/report/inspect_log_test.cc
  replay/report/mcap_writer_test.cc
  replay/log/calibration_poses_test.cc
  replay/log/synthetic_operator_test.cc
  replay/server/server_test.cc
  replay/cli/outputs_unchanged_test.cc
  fuzz/fuzz_regressions_test.cc
  twin/pose_repair_test.cc
)
set_property(SOURCE fuzz/fuzz_regressions_test.cc APPEND PROPERTY COMPILE_DEFINITIONS
  "EGOTWIN_FUZZ_REGRESSIONS=\"${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions\"")
target_include_directories(egotwin_tests PRIVATE ${KDL_PARSER_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(egotwin_tests PRIVATE egotwin_test_support ${orocos_kdl_LIBRARIES}
  ${KDL_PARSER_LIBRARY} GTest::gtest_main)
# The EgoDex importer tests write episodes with HDF5's C API (as replay/ finds it).
pkg_check_modules(LIBHDF5 REQUIRED IMPORTED_TARGET hdf5)
target_link_libraries(egotwin_tests PRIVATE PkgConfig::LIBHDF5)
target_link_libraries(egotwin_tests PRIVATE fcl)
add_dependencies(egotwin_tests egotwin)
# hyparquet and parquet-wasm under Node.js read back what replay/parquet_writer
# writes; the test installs them here from the lock file (npm ci) and skips
# without node.
set(EGOTWIN_PARQUET_READER_DIR "${CMAKE_CURRENT_BINARY_DIR}/parquet-reader")
foreach(file package.json package-lock.json read_parquet.mjs read_parquet_arrow.mjs)
  configure_file(support/node/${file} "${EGOTWIN_PARQUET_READER_DIR}/${file}" COPYONLY)
endforeach()
set_source_files_properties(replay/dataset/parquet_writer_test.cc PROPERTIES
  COMPILE_DEFINITIONS "EGOTWIN_PARQUET_READER_DIR=\"${EGOTWIN_PARQUET_READER_DIR}\"")
# A python with pyarrow and HF datasets reads our Parquet files back
# (tests/support/readers_python.h); $EGOTWIN_PYTHON overrides it, and without
# either those tests skip.
set(EGOTWIN_PYTHON "${PROJECT_BINARY_DIR}/venvs/lerobot/bin/python" CACHE FILEPATH
  "A python with pyarrow and datasets, for the Parquet read-back tests (the lerobot venv has both)")
set_property(SOURCE replay/dataset/parquet_writer_test.cc replay/dataset/parquet_readback_test.cc
  replay/dataset/parquet_reader_test.cc
  APPEND PROPERTY COMPILE_DEFINITIONS "EGOTWIN_PYTHON_DEFAULT=\"${EGOTWIN_PYTHON}\"")
# The replay and audit outputs of the code before the refactor, compared on every bundled log.
set_source_files_properties(replay/cli/outputs_unchanged_test.cc PROPERTIES
  COMPILE_DEFINITIONS "EGOTWIN_OUTPUT_REFERENCES=\"${CMAKE_CURRENT_SOURCE_DIR}/replay/cli/reference\"")
if(EGOTWIN_WITH_EGL)
  target_sources(egotwin_tests PRIVATE render/renderer_test.cc render/golden_test.cc replay/cli/cli_render_test.cc)
endif()
# The dataset export renders its videos; its Parquet files are read back with hyparquet.
if(EGOTWIN_WITH_EGL)
  target_sources(egotwin_tests PRIVATE replay/dataset/dataset_export_test.cc replay/dataset/lerobot_v30_export_test.cc
                                       replay/dataset/lerobot_v30_test.cc)
  set_source_files_properties(replay/dataset/dataset_export_test.cc replay/dataset/lerobot_v30_export_test.cc PROPERTIES
    COMPILE_DEFINITIONS "EGOTWIN_PARQUET_READER_DIR=\"${EGOTWIN_PARQUET_READER_DIR}\"")
endif()
# The ctest names are the gtest names (each parameterised suite names its
# instances); no parameter dumps appended.
gtest_discover_tests(egotwin_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT 600)

add_executable(egotwin-bench bench/egotwin_bench.cc bench/ik_bench.cc bench/retarget_bench.cc bench/replay_bench.cc
  bench/audit_bench.cc bench/stream_bench.cc)
target_include_directories(egotwin-bench PRIVATE ${KDL_PARSER_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(egotwin-bench PRIVATE egotwin_test_support ${orocos_kdl_LIBRARIES}
  ${KDL_PARSER_LIBRARY} CLI11::CLI11 fcl)
set_target_properties(egotwin-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# egotwin-bench peers and the render bench's MuJoCo figures run the scripts
# of tests/bench/peers/ in the peers' venv.
set(EGOTWIN_PEERS_PYTHON "${PROJECT_BINARY_DIR}/venvs/peers/bin/python" CACHE FILEPATH
  "Python of the peers' venv (tests/bench/peers/make_venv.sh)")
set_source_files_properties(bench/render_bench.cc bench/egotwin_bench.cc PROPERTIES COMPILE_DEFINITIONS
  "EGOTWIN_PEERS_PYTHON_DEFAULT=\"${EGOTWIN_PEERS_PYTHON}\";EGOTWIN_BENCH_SOURCE_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/bench\";EGOTWIN_PACKAGE_PYTHON_DEFAULT=\"${PROJECT_BINARY_DIR}/venvs/egotwin/bin/python\"")
if(EGOTWIN_WITH_EGL)
  target_sources(egotwin-bench PRIVATE bench/render_bench.cc bench/bare_gl.cc bench/export_bench.cc)
  target_link_libraries(egotwin-bench PRIVATE OpenGL::OpenGL)
endif()

# The house rules (docs/architecture.md): includes one way down the stack,
# no source file over 700 lines, no function over 120.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME HouseLayout COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layout.py ${PROJECT_SOURCE_DIR})

# The server under abuse: 500 half-open connections and 100 idle streams
# held while /healthz and job submissions are timed (p99 within 200 ms).
add_test(NAME ServerUnderAbuse COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/replay/server/abuse_check.py
  $<TARGET_FILE:egotwin> ${EGOTWIN_SOURCE_ASSETS} logs/synthetic_boxing.jsonl)
set_tests_properties(ServerUnderAbuse PROPERTIES TIMEOUT 300)
# Faults: SIGKILL during a job, an upload and state writes; a full state
# folder and dataset folder (a tmpfs it mounts, else RLIMIT_FSIZE); a lost data root.
add_test(NAME ServerRecoversFromFaults COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/replay/server/faults_check.py
  $<TARGET_FILE:egotwin> ${EGOTWIN_SOURCE_ASSETS}/logs/synthetic_boxing.jsonl)
set_tests_properties(ServerRecoversFromFaults PROPERTIES TIMEOUT 900)
# Foxglove's live protocol as a client written to its published spec sees it
# (Debian's python3-websockets, as the stream tests use).
add_test(NAME FoxgloveLiveProtocol COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/replay/server/foxglove_check.py
  $<TARGET_FILE:egotwin> ${EGOTWIN_SOURCE_ASSETS})
set_tests_properties(FoxgloveLiveProtocol PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# The HTTP API fuzzed from its own OpenAPI description (schemathesis, in the
# venv scripts/python-envs.sh makes; skips, saying why, without it).
set(EGOTWIN_SCHEMATHESIS "${PROJECT_BINARY_DIR}/venvs/api-tests/bin/schemathesis" CACHE FILEPATH
  "schemathesis, for the server's OpenAPI fuzzing test")
add_test(NAME ServerApiFuzzedFromOpenApi COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/replay/server/schemathesis_check.py ${EGOTWIN_SCHEMATHESIS} $<TARGET_FILE:egotwin>
  ${PROJECT_SOURCE_DIR}/replay/server/openapi.json --log ${EGOTWIN_SOURCE_ASSETS}/logs/synthetic_boxing.jsonl)
set_tests_properties(ServerApiFuzzedFromOpenApi PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1500)

# `egotwin replay --mcap` read back by the mcap package (in the venv
# scripts/python-envs.sh makes; skips, saying why, without it).
set(EGOTWIN_MCAP_PYTHON "${PROJECT_BINARY_DIR}/venvs/mcap-tests/bin/python" CACHE FILEPATH
  "Python of a venv with the mcap package, for the MCAP read-back test")
add_test(NAME McapReadByTheMcapPackage COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/replay/report/mcap_check.py ${EGOTWIN_MCAP_PYTHON} $<TARGET_FILE:egotwin>
  ${EGOTWIN_SOURCE_ASSETS}/logs/synthetic_boxing.jsonl)
set_tests_properties(McapReadByTheMcapPackage PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# ROS 2 bags written by rosbags (PyPI) in every container and compression
# the importer reads, imported to 1e-9, replayed against the robot and
# exported (tests/replay/log/rosbag_check.py; the venv from
# scripts/python-envs.sh; skips, saying why, without it).
set(EGOTWIN_ROSBAG_PYTHON "${PROJECT_BINARY_DIR}/venvs/rosbag-tests/bin/python" CACHE FILEPATH
  "Python of a venv with rosbags and mcap, for the ROS 2 bag import test")
add_test(NAME RosbagsReadBack COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/replay/log/rosbag_check.py ${EGOTWIN_ROSBAG_PYTHON} $<TARGET_FILE:egotwin>
  ${EGOTWIN_SOURCE_ASSETS})
set_tests_properties(RosbagsReadBack PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# The real LeRobot reads our exports (tests/python/, docs/datasets.md): the
# first 2 s of every bundled log exported once (the fixture), then read by
# lerobot 0.3.3 (v2.1) and lerobot 0.6.1 (v3.0) against the ALOHA export.
# Their venvs come from scripts/python-envs.sh BUILD_DIR; each test skips,
# saying why, where its venv is absent.
set(EGOTWIN_LEROBOT_PYTHON "${PROJECT_BINARY_DIR}/venvs/lerobot/bin/python" CACHE FILEPATH
  "Python of a venv with lerobot 0.6.1 (LeRobot v3.0), h5py and pyarrow")
set(EGOTWIN_LEROBOT_V21_PYTHON "${PROJECT_BINARY_DIR}/venvs/lerobot-v21/bin/python" CACHE FILEPATH
  "Python of a venv with lerobot 0.3.x (LeRobot v2.1), h5py and pyarrow")
# LeRobot's own compute_stats checks replay/dataset/feature_stats, in the same
# venvs ($EGOTWIN_LEROBOT_PYTHON, $EGOTWIN_LEROBOT_V21_PYTHON override them).
set_source_files_properties(replay/dataset/feature_stats_test.cc PROPERTIES COMPILE_DEFINITIONS
  "EGOTWIN_STATS_SCRIPT=\"${CMAKE_CURRENT_SOURCE_DIR}/replay/dataset/lerobot_stats_reference.py\";EGOTWIN_LEROBOT_PYTHON_DEFAULT=\"${EGOTWIN_LEROBOT_PYTHON}\";EGOTWIN_LEROBOT_V21_PYTHON_DEFAULT=\"${EGOTWIN_LEROBOT_V21_PYTHON}\"")
if(EGOTWIN_WITH_EGL)
  set(lerobot_checks "${CMAKE_CURRENT_SOURCE_DIR}/python")
  set(lerobot_exports "${CMAKE_CURRENT_BINARY_DIR}/lerobot-exports")
  add_test(NAME LeRobotExports COMMAND ${Python3_EXECUTABLE} ${lerobot_checks}/export_logs.py
    $<TARGET_FILE:egotwin> ${lerobot_exports} ${EGOTWIN_SOURCE_ASSETS}/logs
    ${EGOTWIN_LEROBOT_PYTHON} ${EGOTWIN_LEROBOT_V21_PYTHON})
  add_test(NAME LeRobotV21ReadsExport COMMAND ${Python3_EXECUTABLE} ${lerobot_checks}/run_checker.py
    ${EGOTWIN_LEROBOT_V21_PYTHON} ${lerobot_checks}/check_lerobot_v21.py ${lerobot_exports})
  add_test(NAME LeRobotV30ReadsExport COMMAND ${Python3_EXECUTABLE} ${lerobot_checks}/run_checker.py
    ${EGOTWIN_LEROBOT_PYTHON} ${lerobot_checks}/check_lerobot_v30.py ${lerobot_exports})
  set_tests_properties(LeRobotExports PROPERTIES FIXTURES_SETUP lerobot_exports SKIP_RETURN_CODE 77 TIMEOUT 900)
  set_tests_properties(LeRobotV21ReadsExport LeRobotV30ReadsExport PROPERTIES
    FIXTURES_REQUIRED lerobot_exports SKIP_RETURN_CODE 77 TIMEOUT 900)
  # egotwin-bench export's random_frame_decode_ms: LeRobot's decoder, in the same venv.
  set_source_files_properties(bench/export_bench.cc PROPERTIES COMPILE_DEFINITIONS
    "EGOTWIN_LEROBOT_PYTHON=\"${EGOTWIN_LEROBOT_PYTHON}\";EGOTWIN_BENCH_SOURCE_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/bench\"")
endif()

# The Python package's pytest suite (tests/python/test_package.py), in the venv
# scripts/python-envs.sh installs the package into; skips, saying why, without it.
set(EGOTWIN_PACKAGE_PYTHON "${PROJECT_BINARY_DIR}/venvs/egotwin/bin/python" CACHE FILEPATH
  "Python of a venv with the egotwin package and pytest installed")
add_test(NAME PythonPackage COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_package_tests.py
  ${EGOTWIN_PACKAGE_PYTHON} $<TARGET_FILE:egotwin> ${CMAKE_CURRENT_SOURCE_DIR}/python/test_package.py)
set_tests_properties(PythonPackage PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
  ENVIRONMENT "EGOTWIN_ASSETS=${EGOTWIN_SOURCE_ASSETS}")

# Scale-out on real engines (docs/scale-out.md): a Ray head and two workers
# on loopback with one worker killed mid-shard, in the package's venv; and a
# one-node Slurm running the job array and its merge. Each equals the single
# export byte for byte; each skips, saying why, where its engine is absent.
if(EGOTWIN_WITH_EGL)
  add_test(NAME ScaleOutOverRay COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scale_out/ray_check.py
    ${EGOTWIN_PACKAGE_PYTHON} $<TARGET_FILE:egotwin> ${EGOTWIN_SOURCE_ASSETS}/logs)
  add_test(NAME ScaleOutOverSlurm COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scale_out/slurm_check.py
    $<TARGET_FILE:egotwin> ${EGOTWIN_SOURCE_ASSETS}/logs)
  set_tests_properties(ScaleOutOverRay ScaleOutOverSlurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE
    ENVIRONMENT "EGOTWIN_ASSETS=${EGOTWIN_SOURCE_ASSETS}")
endif()
