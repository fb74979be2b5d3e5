# Packaging (Ego-Pi's third task): a small box on the right and a bear doll
# on the left go into a large open box between them. World frame
# (base_link, z up), m, where the synthetic packaging log's hands reach.
name: packaging
description: Put the small box into the big box first, then the bear doll.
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
  # The large box: 22 x 24 x 10 cm, open at the top, 5 mm walls.
  - name: large_box
    xyz: [0.544, 0.005, 1.12]
    color: [0.72, 0.55, 0.35, 1]
    parts:
      - {box: [0.22, 0.24, 0.005], xyz: [0, 0, 0.0025]}
      - {box: [0.005, 0.24, 0.10], xyz: [-0.1075, 0, 0.05]}
      - {box: [0.005, 0.24, 0.10], xyz: [0.1075, 0, 0.05]}
      - {box: [0.21, 0.005, 0.10], xyz: [0, -0.1175, 0.05]}
      - {box: [0.21, 0.005, 0.10], xyz: [0, 0.1175, 0.05]}
  - name: small_box
    box: [0.06, 0.06, 0.06]
    xyz: [0.466, -0.2, 1.15]
    color: [0.85, 0.75, 0.20, 1]
  # The bear doll, sitting: spheres for body, head, ears, muzzle and paws.
  - name: bear_doll
    xyz: [0.47, 0.22, 1.12]
    color: [0.55, 0.36, 0.20, 1]
    parts:
      - {sphere: 0.042, xyz: [0, 0, 0.045]}
      - {sphere: 0.032, xyz: [0, 0, 0.11]}
      - {sphere: 0.012, xyz: [0, 0.024, 0.138]}
      - {sphere: 0.012, xyz: [0, -0.024, 0.138]}
      - {sphere: 0.013, xyz: [-0.028, 0, 0.104], color: [0.80, 0.66, 0.48, 1]}
      - {sphere: 0.016, xyz: [-0.025, 0.035, 0.06]}
      - {sphere: 0.016, xyz: [-0.025, -0.035, 0.06]}
      - {sphere: 0.018, xyz: [-0.035, 0.025, 0.018]}
      - {sphere: 0.018, xyz: [-0.035, -0.025, 0.018]}
