add_library(egotwin_retarget
  actions.cc
  arm_ik.cc
  dg5f_angles.cc
  fingertip_retarget.cc
  hand_map.cc
  hand_skeleton.cc
  keypoint_angles.cc
  manus.cc
  one_euro.cc
  operator_calibration.cc
  wrist_pose.cc
  xr_frames.cc
)
target_link_libraries(egotwin_retarget PUBLIC egotwin_twin PRIVATE yaml-cpp)
