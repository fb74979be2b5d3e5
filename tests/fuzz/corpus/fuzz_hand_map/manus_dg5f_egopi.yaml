# Ego-Pi's Manus -> Tesollo DG-5F mapping, exactly as the paper's
# supplementary material gives it (../shared/FACTS.md): human joint angles
# straight into robot joint space, degrees in, radians out.
# Schema: docs/hand-maps.md. Input x = the 20 Manus ergonomics values of one
# hand, enum slot order (thumb spread, then three flexions; then index,
# middle, ring, pinky, each spread, MCP, PIP, DIP).
name: manus_dg5f_egopi
description: Ego-Pi (CVPR 2026) supplementary Manus mapping to the DG-5F, with Tesollo's per-side signs
robot: r1pro_tesollo
input: manus
units: deg
joints:
  left: lj_dg_{}
  right: rj_dg_{}
# The paper gives no signs; the two DG-5F URDFs mirror their axes, so each
# output also takes the direction sign Tesollo's own node uses per hand
# (tesollodelto/dg5f_ros2 @a5922656, manus_retarget.py).
signs:
  left:  [-1, 1, -1, -1,  1, 1, 1, 1,  1, 1, 1, 1,  1, 1, 1, 1,  -1, 1, 1, 1]
  right: [1, -1, 1, 1,  -1, 1, 1, 1,  -1, 1, 1, 1,  -1, 1, 1, 1,  1, -1, 1, 1]
outputs:
  - {joint: 1_1, terms: [{input: 1, weight: -1}], offset: 38.5, scale: 0.7}  # (38.5 - q1) * 0.7
  - {joint: 1_2, terms: [{input: 0}], offset: 36.0, scale: 1.2}              # (q0 + 36) * 1.2
  - {joint: 1_3, terms: [{input: 2}], offset: 10.0, scale: 1.2}              # (q2 + 10) * 1.2
  - {joint: 1_4, terms: [{input: 3}], offset: 5.0, scale: 1.2}               # (q3 + 5) * 1.2
  - {joint: 2_1, terms: [{input: 4}], scale: 1.0}
  - {joint: 2_2, terms: [{input: 5}], scale: 1.1}
  - {joint: 2_3, terms: [{input: 6}], scale: 1.1}
  - {joint: 2_4, terms: [{input: 7}], scale: 1.0}
  - {joint: 3_1, terms: [{input: 8}]}
  - {joint: 3_2, terms: [{input: 9}]}
  - {joint: 3_3, terms: [{input: 10}]}
  - {joint: 3_4, terms: [{input: 11}]}
  - {joint: 4_1, terms: [{input: 12}]}
  - {joint: 4_2, terms: [{input: 13}]}
  - {joint: 4_3, terms: [{input: 14}]}
  - {joint: 4_4, terms: [{input: 15}]}
  # The little-finger rule: the palm fold follows |pinky spread|, doubled
  # when the pinky is curled (MCP > 55 and PIP > 25 deg), else divided by 1.5.
  - joint: 5_1
    cases:
      - when: [{input: 17, above: 55}, {input: 18, above: 25}]
        terms: [{input: 16, abs: true}]
        scale: 2.0
      - terms: [{input: 16, abs: true}]
        scale: 0.6666666666666666  # 1 / 1.5
  - {joint: 5_2, terms: [{input: 16}]}
  - {joint: 5_3, terms: [{input: 17}]}
  - {joint: 5_4, terms: [{input: 19}]}  # the paper takes the pinky DIP here
