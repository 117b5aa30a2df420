# Pose method: a tracker that measures the tool frame's position and orientation.
#   identify analyze --config docs/examples/pose.yaml
#   identify simulate --config docs/examples/pose.yaml --output docs/examples/pose-data.csv
#   identify calibrate --config docs/examples/pose.yaml
robot: puma560
method: pose
options:
  base: free              # the tracker's frame is unknown: 6 more unknowns
poses: 40                 # random valid poses (analyze, simulate)
seed: 1
errors: 1mm,0.1deg        # simulate: each free parameter off by N(0, e²)
noise: 20um,0.005deg      # the tracker's noise: simulate adds it, calibrate weighs rotation rows by it
data: pose-data.csv       # calibrate: q1..q6, x, y, z, qx, qy, qz, qw in SI
holdout: 0.3              # calibrate: test on 30 % of the poses, fit on the rest
