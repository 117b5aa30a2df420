# The design notes' planar 3-link arm (section 5, "planar 3-link arm, fixed point"):
# x = l1·cosθ1 + l2·cosθ12 + l3·cosθ123, y likewise. The notes give no numbers; these are
# l1 = 1 (the notes fix l1 = 1 as the scale), l2 = 0.8, l3 = 0.5 (the tool point on x3).
name: planar3r
convention: mdh
units: {length: m, angle: deg}
source: "design notes, section 5 (planar 3-link arm); lengths chosen here"
joints:
  - {type: R, alpha: 0, a: 0,   d: 0, theta: 0, limits: [-170, 170]}
  - {type: R, alpha: 0, a: 1.0, d: 0, theta: 0, limits: [-170, 170]}
  - {type: R, alpha: 0, a: 0.8, d: 0, theta: 0, limits: [-170, 170]}
tool: {xyz: [0.5, 0, 0]}
configurations:
  qz: [0, 0, 0]
