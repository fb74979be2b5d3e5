# Galaxea R1 Pro with a Inspire RH56 on each arm.
# Schema: docs/robot-config.md. Poses: xyz in m, rpy in rad (URDF order).
# Mount and camera poses no vendor file gives are estimates: docs/robot-config.md
# gives the reasoning for each.
name: r1pro_inspire
description: Galaxea R1 Pro, Inspire RH56 hands, ZED Mini ego camera, 160-degree wrist fisheyes
# Which models to load where a field names one per source: embedded (the
# project's own, assets/models/, docs/models.md) or vendor (the vendor URDFs,
# found on the model path). `--model-source` overrides it.
model_source: embedded
base:
  urdf:
    embedded: ../models/r1pro/r1pro.urdf
    vendor: package://galaxea_r1pro/r1pro_placeholder_base.urdf
# The vendor's stock parallel grippers, with the RealSense cameras fixed to
# them (the embedded R1 Pro has neither).
remove:
  vendor: [left_gripper_link, right_gripper_link]
mounts:
  - name: left_hand_mount
    urdf:
      embedded: ../models/inspire/inspire_hand_left.urdf
      vendor: package://inspire_rh56_unitree/inspire_hand_left.urdf
    parent: left_arm_link7
    # Flange face: the bottom of arm_link7's mesh (z = -0.0915) on the
    # gripper's axis (x = -0.0295); the hand's -y (toward the fingers) along
    # the arm's -z.
    xyz: [-0.0295, 0, -0.0915]
    rpy: [1.5707963267949, 0, 0]
    group: left_hand
  - name: right_hand_mount
    urdf:
      embedded: ../models/inspire/inspire_hand_right.urdf
      vendor: package://inspire_rh56_unitree/inspire_hand_right.urdf
    parent: right_arm_link7
    xyz: [-0.0295, 0, -0.0915]
    rpy: [1.5707963267949, 0, 0]
    group: right_hand
# What the teleop pipeline drives, per side: the hand (its mount, palm and
# fingertips, thumb to little: the fingertip retargeter and the audit's
# validation) and the arm's IK chain (targets in the base link's frame,
# solved for the tip link, the flange the hand is mounted on).
hands:
  left:
    mount: left_hand_mount
    palm: L_hand_base_link
    fingertips: [L_thumb_tip, L_index_tip, L_middle_tip, L_ring_tip, L_pinky_tip]
  right:
    mount: right_hand_mount
    palm: R_hand_base_link
    fingertips: [R_thumb_tip, R_index_tip, R_middle_tip, R_ring_tip, R_pinky_tip]
arms:
  left: {base: torso_link4, tip: left_arm_link7}
  right: {base: torso_link4, tip: right_arm_link7}
# Hand link pairs the collision audit leaves out: those in contact in every
# sampled hand pose (egotwin allowed-pairs; none on the embedded models,
# whose geometry is clear of itself in the open hand).
collision:
  allowed_pairs:
    embedded: r1pro_inspire.allowed_pairs.embedded.yaml
groups:
  torso: [torso_joint1, torso_joint2, torso_joint3, torso_joint4]
  left_arm: [left_arm_joint1, left_arm_joint2, left_arm_joint3, left_arm_joint4,
             left_arm_joint5, left_arm_joint6, left_arm_joint7]
  right_arm: [right_arm_joint1, right_arm_joint2, right_arm_joint3, right_arm_joint4,
              right_arm_joint5, right_arm_joint6, right_arm_joint7]
cameras:
  # The vendor's zed_link is already an optical frame (z forward, pitched 20
  # degrees down); we take it as the ZED Mini's left lens. HD720 nominal
  # intrinsics (fx = fy = 700 px); real units carry factory calibration.
  - name: ego
    parent: zed_link
    model: pinhole
    width: 1280
    height: 720
    fx: 700
    fy: 700
    cx: 640
    cy: 360
  # 160-degree fisheye on the back of each wrist, 4.5 cm out from the arm's
  # axis and 1 cm above the flange, looking along the fingers (optical z =
  # the arm's -z). Equidistant Kannala-Brandt (k = 0): r = f theta puts the
  # 80-degree rim at 265 px from the centre of a 640 x 480 image.
  - name: left_wrist
    parent: left_arm_link7
    xyz: [0.0155, 0, -0.0815]
    rpy: [3.14159265358979, 0, 0]
    model: fisheye
    width: 640
    height: 480
    fx: 190
    fy: 190
    cx: 320
    cy: 240
    distortion: [0, 0, 0, 0]
    fov_deg: 160
  - name: right_wrist
    parent: right_arm_link7
    xyz: [0.0155, 0, -0.0815]
    rpy: [3.14159265358979, 0, 0]
    model: fisheye
    width: 640
    height: 480
    fx: 190
    fy: 190
    cx: 320
    cy: 240
    distortion: [0, 0, 0, 0]
    fov_deg: 160
