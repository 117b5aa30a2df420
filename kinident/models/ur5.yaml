# Universal Robots UR5 (CB-series), standard DH as published by Universal Robots
# ("DH parameters for calculations of kinematics and dynamics", UR support article), which the
# UR5 laser-tracker data set (kinident/data/ur5-lasertracker) also uses.
# Note: Robotics Toolbox for Python 1.5.0 (models.DH.UR5) has d1 = 0.089459; UR publishes 0.089159.
# Joints 2, 3 and 4 are parallel: the textbook parallel-axis case.
name: ur5
convention: dh
units: {length: m, angle: deg}
source: "Universal Robots, published DH parameters of the UR5"
joints:
  - {type: R, a: 0,        d: 0.089159, alpha: 90,  theta: 0, limits: [-360, 360]}
  - {type: R, a: -0.425,   d: 0,        alpha: 0,   theta: 0, limits: [-360, 360]}
  - {type: R, a: -0.39225, d: 0,        alpha: 0,   theta: 0, limits: [-360, 360]}
  - {type: R, a: 0,        d: 0.10915,  alpha: 90,  theta: 0, limits: [-360, 360]}
  - {type: R, a: 0,        d: 0.09465,  alpha: -90, theta: 0, limits: [-360, 360]}
  - {type: R, a: 0,        d: 0.0823,   alpha: 0,   theta: 0, limits: [-360, 360]}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  qr: [180, 0, 0, 0, 90, 0]
