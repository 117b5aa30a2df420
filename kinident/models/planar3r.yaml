# The planar 3-link arm of the reference fixed-point example (docs/reference-tables.md):
# x = l1·cosθ1 + l2·cosθ12 + l3·cosθ123, y likewise. The example gives no numbers; these are
# l1 = 1 (the example fixes l1 = 1 as the scale), l2 = 0.8, l3 = 0.5 (the tool point on x3).
name: planar3r
convention: mdh
units: {length: m, angle: deg}
source: "planar 3-link arm of the reference fixed-point example (docs/reference-tables.md); lengths chosen here"
joints:
  - {type: R, alpha: 0, a: 0,   d: 0, theta: 0, limits: [-170, 170]}
  - {type: R, alpha: 0, a: 1.0, d: 0, theta: 0, limits: [-170, 170]}
  - {type: R, alpha: 0, a: 0.8, d: 0, theta: 0, limits: [-170, 170]}
tool: {xyz: [0.5, 0, 0]}
configurations:
  qz: [0, 0, 0]
