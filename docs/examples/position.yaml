# Position method: a laser tracker that measures a reflector on the flange.
#   identify analyze --config docs/examples/position.yaml
#   identify poses --config docs/examples/position.yaml --count 40
#   identify simulate --config docs/examples/position.yaml --output docs/examples/position-data.csv
#   identify calibrate --config docs/examples/position.yaml
robot: UR10               # built-in names in any case
method: position
options:
  base: free              # the tracker's frame: 6 unknowns
  tool: free              # the reflector's position on the flange: 3 unknowns
  rod: 0.05               # the reflector 50 mm along the last axis (off it would see θ6 too)
poses: 60
seed: 1
noise: 20um
data: position-data.csv   # q1..q6, x, y, z in metres
holdout: 0.3
