# The UR5 (kinident/models/ur5.yaml: Universal Robots' published DH) carrying the laser
# tracker's 1.5" reflector (SMR) 31 mm above the flange, as the UR5 laser-tracker set's notes
# say. The calibration fits the reflector's position (--tool free) from here.
name: ur5-smr
convention: dh
units: {length: m, angle: deg}
source: "Universal Robots, published DH parameters of the UR5; SMR at (0, 0, 31) mm on the flange"
joints:
  - {type: R, a: 0,        d: 0.089159, alpha: 90,  theta: 0, limits: [-360, 360]}
  - {type: R, a: -0.425,   d: 0,        alpha: 0,   theta: 0, limits: [-360, 360]}
  - {type: R, a: -0.39225, d: 0,        alpha: 0,   theta: 0, limits: [-360, 360]}
  - {type: R, a: 0,        d: 0.10915,  alpha: 90,  theta: 0, limits: [-360, 360]}
  - {type: R, a: 0,        d: 0.09465,  alpha: -90, theta: 0, limits: [-360, 360]}
  - {type: R, a: 0,        d: 0.0823,   alpha: 0,   theta: 0, limits: [-360, 360]}
tool: {xyz: [0, 0, 0.031], rpy: [0, 0, 0]}
