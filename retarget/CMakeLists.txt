add_library(egotwin_retarget
  xr_frames.cc
)
target_link_libraries(egotwin_retarget PUBLIC egotwin_twin)
