# Multi-rod method: one unknown point touched with rods of known, different lengths; the
# data's rod column says which rod each pose carries.
#   identify analyze --config docs/examples/multi-rod.yaml
#   identify simulate --config docs/examples/multi-rod.yaml --output docs/examples/multi-rod-data.csv
#   identify calibrate --config docs/examples/multi-rod.yaml
robot: puma560
method: multi-rod
options:
  point: [0.6, -0.4, 0.3]
  rods: [0.1, 0.07]         # metres beyond the flange
poses: 48
seed: 1
noise: 20um
data: multi-rod-data.csv    # q1..q6 and rod (m)
holdout: 0.3
