# Universal Robots UR5 (CB-series), standard DH as published by Universal Robots
# ("DH parameters for calculations of kinematics and dynamics", UR support article), which the
# UR5 laser-tracker data set (kinident/data/ur5-lasertracker) also uses.
# Note: Robotics Toolbox for Python 1.5.0 (models.DH.UR5) has d1 = 0.089459; UR publishes 0.089159.
# Joints 2, 3 and 4 are parallel: the textbook parallel-axis case.
#
# Names, limits and ratings are Universal Robots' ROS description's (ur_description,
# UniversalRobots/Universal_Robots_ROS2_Description, config/ur5/joint_limits.yaml, from the UR5/CB3
# user manual 3.13 and UR's "Max. joint torques" article): ±360° for every joint but the elbow,
# which ur_description limits to ±180° (the shoulder gets in its way beyond); 180°/s; 150 N·m for
# the base, shoulder and elbow, 28 N·m for the wrists. A URDF written from this file
# (`identify convert ur5 --to urdf`, `calibrate --output-robot robot.urdf`) has ur_description's
# frames: base_link (REP-103, turned 180° about z from UR's base frame), base_link_inertia (UR's
# base frame, DH frame 0), shoulder_link .. wrist_3_link (each joint's origin as in
# ur_description's default kinematics) and tool0 (the flange frame of UR's DH table).
name: ur5
convention: dh
units: {length: m, angle: deg}
source: "Universal Robots, published DH parameters of the UR5; names and limits of ur_description"
joints:
  - {type: R, a: 0,        d: 0.089159, alpha: 90,  theta: 0, limits: [-360, 360], name: shoulder_pan_joint,
     link: shoulder_link, effort: 150, velocity: 180}
  - {type: R, a: -0.425,   d: 0,        alpha: 0,   theta: 0, limits: [-360, 360], name: shoulder_lift_joint,
     link: upper_arm_link, effort: 150, velocity: 180}
  - {type: R, a: -0.39225, d: 0,        alpha: 0,   theta: 0, limits: [-180, 180], name: elbow_joint,
     link: forearm_link, effort: 150, velocity: 180}
  - {type: R, a: 0,        d: 0.10915,  alpha: 90,  theta: 0, limits: [-360, 360], name: wrist_1_joint,
     link: wrist_1_link, effort: 28, velocity: 180}
  - {type: R, a: 0,        d: 0.09465,  alpha: -90, theta: 0, limits: [-360, 360], name: wrist_2_joint,
     link: wrist_2_link, effort: 28, velocity: 180}
  - {type: R, a: 0,        d: 0.0823,   alpha: 0,   theta: 0, limits: [-360, 360], name: wrist_3_joint,
     link: wrist_3_link, effort: 28, velocity: 180}
urdf: {root: base_link, root_rpy: [0, 0, 180], base: base_link_inertia, tool: tool0}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  qr: [180, 0, 0, 0, 90, 0]
