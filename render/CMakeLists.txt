add_library(egotwin_render
  camera_projection.cc
)
target_link_libraries(egotwin_render PUBLIC egotwin_twin)
