# Tesollo's own Manus -> DG-5F mapping, from their ROS 2 node
# (tesollodelto/dg5f_ros2 @a5922656, dg5f_driver/script/manus_retarget/
# manus_retarget.py; the figures are in the vendor models' VENDOR_MAPPING.md).
# Their node computes clamped values but publishes the unclamped ones; this
# preset clamps to the URDF limits, as the node meant to.
# Schema: docs/hand-maps.md. Input x = the 20 Manus values, enum slot order.
name: manus_dg5f_tesollo
description: Tesollo dg5f_ros2 Manus mapping to the DG-5F (base angles, scales, signs, no back-bending, clamped)
robot: r1pro_tesollo
input: manus
units: deg
joints:
  left: lj_dg_{}
  right: rj_dg_{}
signs:
  left:  [-1, 1, -1, -1,  1, 1, 1, 1,  1, 1, 1, 1,  1, 1, 1, 1,  -1, 1, 1, 1]
  right: [1, -1, 1, 1,  -1, 1, 1, 1,  -1, 1, 1, 1,  -1, 1, 1, 1,  1, -1, 1, 1]
# Every output whose value (before the side's sign) is negative becomes 0,
# except the spreads and the palm fold.
no_back_bending:
  except: [2_1, 3_1, 4_1, 5_1, 5_2]
# Scales: [1, 1.6, 1.3, 1.3,  1, 1, 1.3, 1.7,  1, 1, 1.3, 1.7,  1, 1, 1.3, 1.7,  1, 1, 1, 1].
outputs:
  - {joint: 1_1, terms: [{input: 1, weight: -1}], offset: 58.5, scale: 1.0}   # 58.5 - q1
  - {joint: 1_2, terms: [{input: 0}], offset: 20.0, scale: 1.6}               # q0 + 20
  - {joint: 1_3, terms: [{input: 2}], scale: 1.3}
  - {joint: 1_4, terms: [{input: 2, weight: 0.5}, {input: 3, weight: 0.5}], scale: 1.3}  # 0.5 (q2 + q3)
  - {joint: 2_1, terms: [{input: 4}]}
  - {joint: 2_2, terms: [{input: 5}]}
  - {joint: 2_3, terms: [{input: 6}], offset: -40.0, scale: 1.3}              # q6 - 40
  - {joint: 2_4, terms: [{input: 7}], scale: 1.7}
  - {joint: 3_1, terms: [{input: 8}]}
  - {joint: 3_2, terms: [{input: 9}]}
  - {joint: 3_3, terms: [{input: 10}], offset: -30.0, scale: 1.3}             # q10 - 30
  - {joint: 3_4, terms: [{input: 11}], scale: 1.7}
  - {joint: 4_1, terms: [{input: 12}]}
  - {joint: 4_2, terms: [{input: 13}]}
  - {joint: 4_3, terms: [{input: 14}], scale: 1.3}
  - {joint: 4_4, terms: [{input: 15}], scale: 1.7}
  - joint: 5_1
    cases:
      - when: [{input: 17, above: 55}, {input: 18, above: 25}]
        terms: [{input: 16, abs: true}]
        scale: 2.0
      - terms: [{input: 16, abs: true}]
        scale: 0.6666666666666666  # 1 / 1.5
  - {joint: 5_2, terms: [{input: 16}]}
  - {joint: 5_3, terms: [{input: 17}]}
  - {joint: 5_4, terms: [{input: 18}]}
