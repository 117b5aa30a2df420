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
# The UR5's repeatability, a floor of the predicted accuracy that no model removes. UR states
# ±0.1 mm: ISO 9283's RP = mean + 3 sd of the distance to the mean position. For a return error
# with sd σ per axis that is 3.6σ, and its RMS (what `repeatability` means here) is √3·σ ≈ 0.48 RP.
defaults:
  repeatability: 0.00005
