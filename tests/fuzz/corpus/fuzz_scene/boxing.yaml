# Boxing (Ego-Pi's second task): a box with a lid hinged on its far edge,
# and a block beside it on the right. World frame (base_link, z up), m,
# where the synthetic boxing log's hands reach.
name: boxing
description: Open the box, then place the block inside.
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
  # An open-topped box 16 x 20 x 7 cm (5 mm walls), its front edge at x = 0.22.
  - name: box
    xyz: [0.524, 0.04, 1.12]
    color: [0.76, 0.62, 0.42, 1]
    parts:
      - {box: [0.16, 0.20, 0.005], xyz: [0, 0, 0.0025]}
      - {box: [0.005, 0.20, 0.07], xyz: [-0.0775, 0, 0.035]}
      - {box: [0.005, 0.20, 0.07], xyz: [0.0775, 0, 0.035]}
      - {box: [0.15, 0.005, 0.07], xyz: [0, -0.0975, 0.035]}
      - {box: [0.15, 0.005, 0.07], xyz: [0, 0.0975, 0.035]}
  # The lid, closed; its frame on the hinge line (the box's far top edge).
  - name: lid
    xyz: [0.604, 0.04, 1.19]
    color: [0.70, 0.56, 0.36, 1]
    parts:
      - {box: [0.165, 0.205, 0.005], xyz: [-0.0825, 0, 0.0025]}
  - name: block
    box: [0.05, 0.05, 0.05]
    xyz: [0.466, -0.15, 1.145]
    color: [0.15, 0.35, 0.80, 1]
