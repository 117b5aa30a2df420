# PUMA 560 exactly as in the reference identifiability tables (docs/reference-tables.md), in
# Craig's modified DH ("Introduction to Robotics", Fig. 3.21). Craig's text has a3 and d3 the
# other way round (a3 = 0.0203 m, d3 = 0.125 m); the tables use a3 = 0.1254, d3 = 0.0203. The
# rank structure is the same either way. Joint limits: the PUMA 560 joint ranges Craig lists
# (J2 -225..45, J3 -45..225 in his signs).
name: puma560
convention: mdh
units: {length: m, angle: deg}
source: "reference identifiability tables (docs/reference-tables.md): Craig modified DH, a3/d3 swapped w.r.t. Craig"
joints:
  - {type: R, alpha: 0,   a: 0,      d: 0,      theta: 0, limits: [-160, 160]}
  - {type: R, alpha: -90, a: 0,      d: 0,      theta: 0, limits: [-225, 45]}
  - {type: R, alpha: 0,   a: 0.4318, d: 0.0203, theta: 0, limits: [-45, 225]}
  - {type: R, alpha: -90, a: 0.1254, d: 0.4318, theta: 0, limits: [-110, 170]}
  - {type: R, alpha: 90,  a: 0,      d: 0,      theta: 0, limits: [-100, 100]}
  - {type: R, alpha: -90, a: 0,      d: 0,      theta: 0, limits: [-266, 266]}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  ready: [0, -90, 90, 0, 0, 0]
# The reference tables' settings (docs/reference-tables.md): the touched point(s) and the
# hinge loop's placement of the arm. The plane z = 0.3 m passes through the point.
defaults:
  # The reference tables' probe: a rod of 0.1 m along the last joint axis (D6 = 0.1 m, known),
  # and the multi-rod experiment's two rods (docs/reference-tables.md).
  rod: 0.1
  rods: [0.1, 0.07]
  point: [0.6, -0.4, 0.3]
  points: [[0.6, -0.4, 0.3], [0.5, 0.3, -0.2]]
  plane: [0, 0, 1, 0.3]
  placement: [90, 0.5, 0, 0.2]
