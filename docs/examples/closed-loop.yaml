# Closed-loop method (Bennett & Hollerbach): the flange holds the handle of a door hinge, the
# arm and the hinge form one loop; only the arm's joint readings are recorded.
#   identify analyze --config docs/examples/closed-loop.yaml
#   identify simulate --config docs/examples/closed-loop.yaml --output docs/examples/closed-loop-data.csv
#   identify calibrate --config docs/examples/closed-loop.yaml
robot: puma560
method: closed-loop
options:
  placement: [90, 0.5, 0, 0.2]   # the hinge row: alpha0 (deg), a0 (m), theta1 (deg), d1 (m)
  handle: 0.05                   # the handle's offset from the hinge axis (m)
poses: 40
seed: 1
noise: 20um
data: closed-loop-data.csv       # q1..q6 (the hinge is not sensed)
holdout: 0.3
