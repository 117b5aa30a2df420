# The UR5 laser-tracker set (README: Real data) calibrated as the files come off the tracker:
#   identify calibrate --config docs/examples/ur5-tracker.yaml
# with the set's CSV files in docs/examples/data/ur5-lasertracker/, or anywhere else:
#   identify calibrate --config docs/examples/ur5-tracker.yaml \
#       --data DIR/3D_UR5_uncalibrated_grid_cleaned.csv --validate DIR/3D_UR5_uncalibrated_random_cleaned.csv
# (a file given on the command line is read with the column mapping below).
robot: robots/ur5-smr.yaml          # paths are relative to this file's folder
method: position
options: {base: free, tool: free}   # the tracker's frame and the reflector on the flange are unknown
data:                               # the 1,000 grid poses, for the fit
  file: data/ur5-lasertracker/3D_UR5_uncalibrated_grid_cleaned.csv
  joints: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6]
  position: [x_t + x_dif, y_t + y_dif, z_t + z_dif]   # measured = commanded target + tracker difference
  units: {joints: deg, position: mm}
validate: data/ur5-lasertracker/3D_UR5_uncalibrated_random_cleaned.csv   # the 20 random poses, same columns
