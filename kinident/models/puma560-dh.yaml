# PUMA 560 in standard DH, as Peter Corke's Robotics Toolbox for Python models it
# (roboticstoolbox.models.DH.Puma560, version 1.5.0; Corke, "Robotics, Vision and Control").
# Its FK at q = 0 is the pure translation (0.4521, -0.15005, 1.10363);
# tests/fixtures/rtb_puma560_dh.json holds the toolbox's own fkine numbers.
name: puma560-dh
convention: dh
units: {length: m, angle: deg}
source: "Corke, Robotics Toolbox for Python 1.5.0, models.DH.Puma560"
joints:
  - {type: R, a: 0,      d: 0.67183, alpha: 90,  theta: 0, limits: [-160, 160]}
  - {type: R, a: 0.4318, d: 0,       alpha: 0,   theta: 0, limits: [-45, 225]}
  - {type: R, a: 0.0203, d: 0.15005, alpha: -90, theta: 0, limits: [-225, 45]}
  - {type: R, a: 0,      d: 0.4318,  alpha: 90,  theta: 0, limits: [-110, 170]}
  - {type: R, a: 0,      d: 0,       alpha: -90, theta: 0, limits: [-100, 100]}
  - {type: R, a: 0,      d: 0,       alpha: 0,   theta: 0, limits: [-266, 266]}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  qr: [0, 90, -90, 0, 0, 0]
  qs: [0, 0, -90, 0, 0, 0]
  qn: [0, 45, -180, 0, 45, 0]
