# Fixed-point method: a probe on the flange touches one unknown point; only the joint
# readings are recorded.
#   identify analyze --config docs/examples/fixed-point.yaml
#   identify simulate --config docs/examples/fixed-point.yaml --output docs/examples/fixed-point-data.csv
#   identify calibrate --config docs/examples/fixed-point.yaml
robot: puma560
method: fixed-point
options:
  point: [0.6, -0.4, 0.3]   # where the poses are made; the calibration treats it as unknown
  rod: 0.1                  # the probe along the last axis (m)
poses: 40
seed: 1
noise: 20um
data: fixed-point-data.csv  # q1..q6, joint readings in radians
holdout: 0.3
