# replay/: one library per stage, each linking only the stages below it:
#   log -> pipeline -> report, dataset -> commands -> server, cli, python
# (docs/architecture.md has the graph). A tool that only reads logs links
# egotwin_log alone.
add_subdirectory(log)
add_subdirectory(pipeline)
add_subdirectory(report)
add_subdirectory(dataset)
add_subdirectory(commands)
add_subdirectory(server)
add_subdirectory(cli)
if(EGOTWIN_PYTHON_MODULE)
  add_subdirectory(python)
endif()
