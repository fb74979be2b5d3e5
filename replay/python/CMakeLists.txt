# The Python package's compiled core, egotwin._core (nanobind), and its
# type stubs; the pure-Python part is replay/python/egotwin/.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_VARIABLE nanobind_ROOT OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE nanobind_status)
if(NOT nanobind_status EQUAL 0)
  message(FATAL_ERROR "EGOTWIN_PYTHON_MODULE needs nanobind in ${Python_EXECUTABLE} (pip install nanobind)")
endif()
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_core NB_STATIC
  module.cc
  bind_model.cc
  bind_retarget.cc
  bind_collision.cc
  bind_commands.cc
)
target_link_libraries(_core PRIVATE egotwin_commands egotwin_render)
# Beside a copy of the package's Python files, so the build folder imports as is.
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/egotwin)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/egotwin/*)
add_custom_target(egotwin_python_sources ALL
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${package_sources} ${package_dir}
  DEPENDS ${package_sources})
nanobind_add_stub(_core_stub
  MODULE egotwin._core
  OUTPUT ${package_dir}/_core.pyi
  PYTHON_PATH ${CMAKE_CURRENT_BINARY_DIR}
  MARKER_FILE ${package_dir}/py.typed
  DEPENDS _core egotwin_python_sources)

if(SKBUILD)
  install(TARGETS _core LIBRARY DESTINATION egotwin)
  install(FILES ${package_dir}/_core.pyi ${package_dir}/py.typed DESTINATION egotwin)
endif()
