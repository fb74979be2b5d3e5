add_library(egotwin_render
  camera_projection.cc
  skeleton_overlay.cc
  scene.cc
  image.cc
  mesh_lod.cc
)
target_link_libraries(egotwin_render PUBLIC egotwin_twin egotwin_opencv PRIVATE meshoptimizer::meshoptimizer)
# EGOTWIN_HAVE_EGL says to dependants whether render/egl_context.h and
# render/renderer.h are built.
if(EGOTWIN_WITH_EGL)
  target_sources(egotwin_render PRIVATE egl_context.cc renderer.cc)
  target_link_libraries(egotwin_render PRIVATE OpenGL::OpenGL OpenGL::EGL)
  target_compile_definitions(egotwin_render PUBLIC EGOTWIN_HAVE_EGL=1)
else()
  target_compile_definitions(egotwin_render PUBLIC EGOTWIN_HAVE_EGL=0)
endif()
