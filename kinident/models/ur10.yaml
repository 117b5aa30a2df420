# Universal Robots UR10 (CB-series), standard DH as published by Universal Robots
# ("DH parameters for calculations of kinematics and dynamics", UR support article);
# the same numbers as Robotics Toolbox for Python 1.5.0, models.DH.UR10.
name: ur10
convention: dh
units: {length: m, angle: deg}
source: "Universal Robots, published DH parameters of the UR10"
joints:
  - {type: R, a: 0,       d: 0.1273,   alpha: 90,  theta: 0, limits: [-360, 360]}
  - {type: R, a: -0.612,  d: 0,        alpha: 0,   theta: 0, limits: [-360, 360]}
  - {type: R, a: -0.5723, d: 0,        alpha: 0,   theta: 0, limits: [-360, 360]}
  - {type: R, a: 0,       d: 0.163941, alpha: 90,  theta: 0, limits: [-360, 360]}
  - {type: R, a: 0,       d: 0.1157,   alpha: -90, theta: 0, limits: [-360, 360]}
  - {type: R, a: 0,       d: 0.0922,   alpha: 0,   theta: 0, limits: [-360, 360]}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  qr: [180, 0, 0, 0, 90, 0]
