# A planar parallelogram four-bar linkage, all four joints sensed (docs/reference-tables.md,
# cause 3: "inherent mechanism singularities"). The chain runs crank (a1 = 0.3), coupler
# (a2 = 0.5), rocker (a3 = 0.3) and the ground link, which is the tool frame: it closes the
# loop on the base frame (0.5 m along x, turned 180 deg). Opposite links are equal.
# The limits keep the parallelogram branch q = (phi, -phi, phi + 180, -phi).
name: fourbar
convention: mdh
units: {length: m, angle: deg}
loop: closed
source: "parallelogram four-bar of the reference tables, cause 3 (docs/reference-tables.md); dimensions chosen here"
joints:
  - {type: R, alpha: 0, a: 0,   d: 0, theta: 0, limits: [20, 160]}
  - {type: R, alpha: 0, a: 0.3, d: 0, theta: 0, limits: [-160, -20]}
  - {type: R, alpha: 0, a: 0.5, d: 0, theta: 0, limits: [200, 340]}
  - {type: R, alpha: 0, a: 0.3, d: 0, theta: 0, limits: [-160, -20]}
tool: {xyz: [0.5, 0, 0], rpy: [0, 0, 180]}
configurations:
  phi90: [90, -90, 270, -90]
