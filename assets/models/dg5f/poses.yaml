# Known poses of the embedded DG-5F, joint angles in rad (both sides; joints
# not named stay at 0), found on the embedded geometry by
# scripts/find-poses.sh (docs/models.md); tests/twin/embedded_models_test.cc
# checks them. Fist: each finger curled toward its limits until its tip
# touches the palm (the little finger reaches its limits first). Pinch: the
# index curled onto the thumb's tip. The left hand's thumb joints and 5_1
# turn the other way (mirrored axes).
open: {}
fist:
  rj_dg_2_2: 1.6147
  rj_dg_2_3: 1.2637
  rj_dg_2_4: 1.2637
  rj_dg_3_2: 1.5452
  rj_dg_3_3: 1.2417
  rj_dg_3_4: 1.2417
  rj_dg_4_2: 1.5514
  rj_dg_4_3: 1.2809
  rj_dg_4_4: 1.2809
  rj_dg_5_3: 1.5707
  rj_dg_5_4: 1.5707
  lj_dg_2_2: 1.6183
  lj_dg_2_3: 1.2665
  lj_dg_2_4: 1.2665
  lj_dg_3_2: 1.5473
  lj_dg_3_3: 1.2433
  lj_dg_3_4: 1.2433
  lj_dg_4_2: 1.5518
  lj_dg_4_3: 1.2813
  lj_dg_4_4: 1.2813
  lj_dg_5_3: 1.5707
  lj_dg_5_4: 1.5707
pinch:
  rj_dg_1_1: 0.4800
  rj_dg_1_2: -0.9600
  rj_dg_1_3: 0.3600
  rj_dg_1_4: 0.3600
  rj_dg_2_2: 1.0801
  rj_dg_2_3: 0.8453
  rj_dg_2_4: 0.8453
  lj_dg_1_1: -0.4800
  lj_dg_1_2: 0.9600
  lj_dg_1_3: -0.3600
  lj_dg_1_4: -0.3600
  lj_dg_2_2: 1.0722
  lj_dg_2_3: 0.8391
  lj_dg_2_4: 0.8391
