# libFuzzer targets (EGOTWIN_FUZZ=ON, clang): one per parser, each linked
# with the library that holds it, built with ASan and UBSan (the top-level
# CMakeLists.txt sets the flags). scripts/fuzz.sh builds and runs them over
# the seed corpora in tests/fuzz/corpus/TARGET.
set(fuzz_targets
  fuzz_request_head:egotwin_server fuzz_multipart:egotwin_server fuzz_job_request:egotwin_server
  fuzz_stream_sample:egotwin_server fuzz_urdf:egotwin_twin fuzz_mesh:egotwin_twin
  fuzz_robot_config:egotwin_twin fuzz_hand_map:egotwin_retarget fuzz_scene:egotwin_twin
  fuzz_log:egotwin_log fuzz_egodex:egotwin_log fuzz_rosbag:egotwin_log)
add_custom_target(fuzz-targets)
foreach(entry ${fuzz_targets})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 library)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${library})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE EGOTWIN_FUZZ_ASSETS="${EGOTWIN_SOURCE_ASSETS}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz-targets ${name})
endforeach()
