# Known poses of the embedded Inspire hand, actuated joints in rad (mimic
# joints follow; joints not named stay at 0), found on the embedded geometry
# by scripts/find-poses.sh (docs/models.md); tests/twin/embedded_models_test.cc
# checks them. Fist: the four fingers curled until their tips touch the
# palm. Pinch: the index curled onto the thumb's tip.
open: {}
fist:
  R_index_proximal_joint: 1.7000
  R_middle_proximal_joint: 1.6569
  R_pinky_proximal_joint: 1.7000
  R_ring_proximal_joint: 1.6874
  L_index_proximal_joint: 1.7000
  L_middle_proximal_joint: 1.6630
  L_pinky_proximal_joint: 1.7000
  L_ring_proximal_joint: 1.6850
pinch:
  R_index_proximal_joint: 0.8838
  R_thumb_proximal_pitch_joint: 0.3255
  R_thumb_proximal_yaw_joint: 0.8463
  L_index_proximal_joint: 0.9288
  L_thumb_proximal_pitch_joint: 0.3464
  L_thumb_proximal_yaw_joint: 0.9009
