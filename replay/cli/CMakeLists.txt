# The `egotwin` command line.
add_executable(egotwin main.cc cli_options.cc dataset_merge_command.cc model_commands.cc slurm_script_command.cc
  serve_command.cc)
target_link_libraries(egotwin PRIVATE egotwin_server egotwin_commands CLI11::CLI11)
set_target_properties(egotwin PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(SKBUILD)
  install(TARGETS egotwin RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})
else()
  install(TARGETS egotwin RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
