# Multi-point method: the probe touches several unknown points; the data's group column says
# which point each pose touches.
#   identify analyze --config docs/examples/multi-point.yaml
#   identify simulate --config docs/examples/multi-point.yaml --output docs/examples/multi-point-data.csv
#   identify calibrate --config docs/examples/multi-point.yaml
robot: puma560
method: multi-point
options:
  points: [[0.6, -0.4, 0.3], [0.5, 0.3, -0.2]]
  rod: 0.1
poses: 48
seed: 1
noise: 20um
data: multi-point-data.csv  # q1..q6 and group (0, 1, ...)
holdout: 0.3
