# Known poses of the embedded DG-5F, joint angles in rad (both sides; joints
# not named stay at 0). Found on the embedded geometry by bisection along a
# curl (docs/models.md); tests/twin/embedded_models_test.cc checks them.
# The left hand's thumb joints and 5_1 turn the other way (mirrored axes).
open: {}
# Index, middle and ring tips on the palm; the little finger curled to its
# limits, which stop its tip 11 mm short of the palm (folding it in with 5_1
# runs it into the ring finger); the thumb open.
fist:
  rj_dg_2_2: 1.3552
  rj_dg_2_3: 1.3552
  rj_dg_2_4: 1.1858
  rj_dg_3_2: 1.3552
  rj_dg_3_3: 1.3552
  rj_dg_3_4: 1.1858
  rj_dg_4_2: 1.3552
  rj_dg_4_3: 1.3552
  rj_dg_4_4: 1.1858
  rj_dg_5_3: 1.5707
  rj_dg_5_4: 1.5707
  lj_dg_2_2: 1.3552
  lj_dg_2_3: 1.3552
  lj_dg_2_4: 1.1858
  lj_dg_3_2: 1.3552
  lj_dg_3_3: 1.3552
  lj_dg_3_4: 1.1858
  lj_dg_4_2: 1.3552
  lj_dg_4_3: 1.3552
  lj_dg_4_4: 1.1858
  lj_dg_5_3: 1.5707
  lj_dg_5_4: 1.5707
# Thumb and index tips touching.
pinch:
  rj_dg_1_1: 0.48
  rj_dg_1_2: -0.96
  rj_dg_1_3: 0.36
  rj_dg_1_4: 0.36
  rj_dg_2_2: 0.888
  rj_dg_2_3: 0.74
  rj_dg_2_4: 0.592
  lj_dg_1_1: -0.48
  lj_dg_1_2: 0.96
  lj_dg_1_3: -0.36
  lj_dg_1_4: -0.36
  lj_dg_2_2: 0.888
  lj_dg_2_3: 0.74
  lj_dg_2_4: 0.592
