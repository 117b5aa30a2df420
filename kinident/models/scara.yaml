# A four-axis SCARA (RRPR) in Craig's modified DH. Link lengths are those of the Adept Cobra
# s600 (inner link 325 mm, outer link 275 mm, Z stroke 210 mm, column height 387 mm; Adept
# Cobra s600 data sheet, also Corke's toolbox models.DH.Cobra600). All four axes are parallel,
# so only the sum of the d's along them is identifiable.
name: scara
convention: mdh
units: {length: m, angle: deg}
source: "Adept Cobra s600 data sheet dimensions (as in Corke's toolbox, models.DH.Cobra600)"
joints:
  - {type: R, alpha: 0,   a: 0,     d: 0.387, theta: 0, limits: [-105, 105]}
  - {type: R, alpha: 0,   a: 0.325, d: 0,     theta: 0, limits: [-150, 150]}
  - {type: P, alpha: 180, a: 0.275, d: 0,     theta: 0, limits: [0, 0.210]}
  - {type: R, alpha: 0,   a: 0,     d: 0,     theta: 0, limits: [-360, 360]}
tool: {xyz: [0, 0, 0.05]}
configurations:
  qz: [0, 0, 0.1, 0]
