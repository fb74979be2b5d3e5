# Tomato sorting (Ego-Pi's first task): three tomatoes between a red bowl on
# the right and a green bowl on the left. World frame (the robot's
# base_link, z up), m. The objects sit where the synthetic tomato-sorting
# log's grasps and releases put the hands (replay/log/synthetic_scenarios.cc)
# with the replay's arm posture.
name: tomato_sorting
description: Sort the tomatoes by colour into the red and the green bowl.
objects:
  # The table: its top at z = 1.12 m, its near edge 0.31 m ahead of the
  # base, over the chassis; legs and a panel at the far edge only, clear of it.
  - name: table
    xyz: [0.56, 0, 0]
    color: [0.62, 0.47, 0.33, 1]
    parts:
      - {box: [0.50, 1.10, 0.03], xyz: [0, 0, 1.105]}
      - {box: [0.04, 0.04, 1.09], xyz: [0.21, 0.51, 0.545]}
      - {box: [0.04, 0.04, 1.09], xyz: [0.21, -0.51, 0.545]}
      - {box: [0.02, 0.98, 0.60], xyz: [0.22, 0, 0.79], color: [0.55, 0.41, 0.28, 1]}
  - name: red_tomato_1
    sphere: 0.032
    xyz: [0.46, -0.115, 1.152]
    color: [0.80, 0.10, 0.06, 1]
  - name: red_tomato_2
    sphere: 0.032
    xyz: [0.482, -0.045, 1.152]
    color: [0.84, 0.14, 0.08, 1]
  - name: green_tomato
    sphere: 0.031
    xyz: [0.475, 0.08, 1.151]
    color: [0.35, 0.62, 0.16, 1]
  - name: red_bowl
    mesh: meshes/bowl.obj
    xyz: [0.486, -0.26, 1.12]
    color: [0.78, 0.16, 0.14, 1]
  - name: green_bowl
    mesh: meshes/bowl.obj
    xyz: [0.486, 0.26, 1.12]
    color: [0.20, 0.55, 0.25, 1]
