# Plane method (Zhong & Lewis): the probe touches an unknown plane.
#   identify analyze --config docs/examples/plane.yaml
#   identify simulate --config docs/examples/plane.yaml --output docs/examples/plane-data.csv
#   identify calibrate --config docs/examples/plane.yaml
robot: puma560
method: plane
options:
  plane: [0, 0, 1, 0.3]     # normal, then h with n·p = h: the table 0.3 m above the base
  rod: 0.1
poses: 48
seed: 1
noise: 20um
data: plane-data.csv        # q1..q6
holdout: 0.3
