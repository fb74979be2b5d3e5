# Ego-Pi's HaMeR -> Tesollo DG-5F mapping, as the paper gives it
# (../shared/FACTS.md): radians in, radians out. The inputs are the 20
# angles that retarget/keypoint_angles.h makes from 21 HaMeR keypoints, in
# DG-5F joint order and in the right DG-5F's joint directions (docs/hand-maps.md).
# Schema: docs/hand-maps.md.
name: hamer_dg5f_egopi
description: Ego-Pi (CVPR 2026) HaMeR keypoint-angle mapping to the DG-5F
robot: r1pro_tesollo
input: keypoint_angles
units: rad
joints:
  left: lj_dg_{}
  right: rj_dg_{}
# The angles are in the right hand's joint directions; the left DG-5F URDF
# mirrors the axes of these joints (its limits are the right's, negated).
signs:
  left:  [-1, -1, -1, -1,  -1, 1, 1, 1,  -1, 1, 1, 1,  -1, 1, 1, 1,  -1, -1, 1, 1]
outputs:
  - {joint: 1_1, terms: [{input: 0}]}
  - {joint: 1_2, terms: [{input: 1}]}
  - {joint: 1_3, terms: [{input: 2}]}
  - {joint: 1_4, terms: [{input: 3}]}
  - {joint: 2_1, terms: [{input: 4}], offset: -0.12}               # q4 - 0.12
  - {joint: 2_2, terms: [{input: 5}]}
  - {joint: 2_3, terms: [{input: 6}], offset: 0.18, scale: 1.1}    # (q6 + 0.18) * 1.1
  - {joint: 2_4, terms: [{input: 7}], offset: 0.18, scale: 1.1}
  - {joint: 3_1, terms: [{input: 8}]}
  - {joint: 3_2, terms: [{input: 9}]}
  - {joint: 3_3, terms: [{input: 10}], offset: 0.18, scale: 1.1}
  - {joint: 3_4, terms: [{input: 11}], offset: 0.18, scale: 1.1}
  - {joint: 4_1, terms: [{input: 12}], offset: 0.09}               # q12 + 0.09
  - {joint: 4_2, terms: [{input: 13}]}
  - {joint: 4_3, terms: [{input: 14}], scale: 0.9}
  - {joint: 4_4, terms: [{input: 15}]}
  - {joint: 5_1, terms: [{input: 16}], scale: -1.1}
  - {joint: 5_2, terms: [{input: 17}], offset: 0.24}               # q17 + 0.24
  - {joint: 5_3, terms: [{input: 18}], scale: 1.2}
  - {joint: 5_4, terms: [{input: 19}], scale: 1.3}
