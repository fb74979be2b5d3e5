# Manus -> Inspire RH56 (6 actuators): egotwin's own mapping; the reasoning
# is in docs/hand-maps.md. Mimic joints follow their leaders (the URDF's
# multipliers), so only the six actuated joints are mapped.
# Input x = the 20 Manus values, enum slot order, degrees.
name: manus_inspire
description: egotwin's Manus mapping to the Inspire hand's 6 actuators
robot: r1pro_inspire
input: manus
units: deg
joints:
  left: L_{}_joint
  right: R_{}_joint
outputs:
  # Thumb yaw (opposition, 0..1.3 rad) from the thumb's spread (palmar
  # abduction): 0 at the glove's rest spread of -20 deg (the offset Tesollo's
  # node uses), the yaw's end stop at +40 deg.
  - {joint: thumb_proximal_yaw, terms: [{input: 0}], offset: 20.0, scale: 1.25}
  # Thumb pitch (0..0.5 rad) drives three links bending 1 : 1.6 : 2.4
  # (5 x pitch in all), so it takes a fifth of the human MCP + IP flexion.
  - {joint: thumb_proximal_pitch, terms: [{input: 2, weight: 0.2}, {input: 3, weight: 0.2}]}
  # Each finger's proximal joint drives its intermediate 1:1, so the two
  # bend 2 x proximal together: half the human MCP + PIP flexion. The
  # Inspire finger has no DIP; the glove's DIP is not used.
  - {joint: index_proximal, terms: [{input: 5, weight: 0.5}, {input: 6, weight: 0.5}]}
  - {joint: middle_proximal, terms: [{input: 9, weight: 0.5}, {input: 10, weight: 0.5}]}
  - {joint: ring_proximal, terms: [{input: 13, weight: 0.5}, {input: 14, weight: 0.5}]}
  - {joint: pinky_proximal, terms: [{input: 17, weight: 0.5}, {input: 18, weight: 0.5}]}
