# Known poses of the embedded Inspire hand, actuated joints in rad (mimic
# joints follow; joints not named stay at 0). Found on the embedded geometry
# by bisection along a curl (docs/models.md); tests/twin/embedded_models_test.cc
# checks them.
open: {}
# The four finger tips on the palm; the thumb open.
fist:
  R_index_proximal_joint: 1.6058
  R_middle_proximal_joint: 1.6129
  R_ring_proximal_joint: 1.6368
  R_pinky_proximal_joint: 1.6608
  L_index_proximal_joint: 1.6395
  L_middle_proximal_joint: 1.6129
  L_ring_proximal_joint: 1.6368
  L_pinky_proximal_joint: 1.6608
# Thumb and index tips touching.
pinch:
  R_thumb_proximal_yaw_joint: 0.806
  R_thumb_proximal_pitch_joint: 0.31
  R_index_proximal_joint: 0.884
  L_thumb_proximal_yaw_joint: 0.858
  L_thumb_proximal_pitch_joint: 0.33
  L_index_proximal_joint: 0.918
