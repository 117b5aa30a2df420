# Stanford arm (Scheinman), standard DH with a prismatic joint 3, as in Robotics Toolbox for
# Python 1.5.0 (models.DH.Stanford; after Paul, "Robot Manipulators", 1981). The toolbox's
# a3 = 0.0203 m and fixed theta3 = -90 deg are kept as it has them.
name: stanford
convention: dh
units: {length: m, angle: deg}
source: "Corke, Robotics Toolbox for Python 1.5.0, models.DH.Stanford (after Paul 1981)"
joints:
  - {type: R, a: 0,      d: 0.412, alpha: -90, theta: 0,   limits: [-170, 170]}
  - {type: R, a: 0,      d: 0.154, alpha: 90,  theta: 0,   limits: [-170, 170]}
  - {type: P, a: 0.0203, d: 0,     alpha: 0,   theta: -90, limits: [0.3048, 1.27]}
  - {type: R, a: 0,      d: 0,     alpha: -90, theta: 0,   limits: [-170, 170]}
  - {type: R, a: 0,      d: 0,     alpha: 90,  theta: 0,   limits: [-90, 90]}
  - {type: R, a: 0,      d: 0,     alpha: 0,   theta: 0,   limits: [-170, 170]}
configurations:
  qz: [0, 0, 0.5, 0, 0, 0]
