# Universal Robots UR3 (CB-series), standard DH as published by Universal Robots
# ("DH parameters for calculations of kinematics and dynamics", UR support article): d1 = 0.1519,
# a2 = -0.24365, a3 = -0.21325, d4 = 0.11235, d5 = 0.08535, d6 = 0.0819 m. Joints 2, 3 and 4 are
# parallel.
#
# Names, limits and ratings are Universal Robots' ROS description's (ur_description,
# UniversalRobots/Universal_Robots_ROS2_Description, config/ur3/joint_limits.yaml, from the UR3/CB3
# user manual 3.13 and UR's "Max. joint torques" article): ±360° for the first five joints but the
# elbow, which ur_description limits to ±180° (the shoulder gets in its way beyond); the last joint
# turns without limit (continuous); 180°/s for the base, shoulder and elbow, 360°/s for the wrists;
# 56 N·m for the base and shoulder, 28 N·m for the elbow, 12 N·m for the wrists. A URDF written
# from this file has ur_description's frames (see ur5.yaml).
name: ur3
convention: dh
units: {length: m, angle: deg}
source: "Universal Robots, published DH parameters of the UR3; names and limits of ur_description"
joints:
  - {type: R, a: 0,        d: 0.1519,  alpha: 90,  theta: 0, limits: [-360, 360], name: shoulder_pan_joint,
     link: shoulder_link, effort: 56, velocity: 180}
  - {type: R, a: -0.24365, d: 0,       alpha: 0,   theta: 0, limits: [-360, 360], name: shoulder_lift_joint,
     link: upper_arm_link, effort: 56, velocity: 180}
  - {type: R, a: -0.21325, d: 0,       alpha: 0,   theta: 0, limits: [-180, 180], name: elbow_joint,
     link: forearm_link, effort: 28, velocity: 180}
  - {type: R, a: 0,        d: 0.11235, alpha: 90,  theta: 0, limits: [-360, 360], name: wrist_1_joint,
     link: wrist_1_link, effort: 12, velocity: 360}
  - {type: R, a: 0,        d: 0.08535, alpha: -90, theta: 0, limits: [-360, 360], name: wrist_2_joint,
     link: wrist_2_link, effort: 12, velocity: 360}
  - {type: R, a: 0,        d: 0.0819,  alpha: 0,   theta: 0, name: wrist_3_joint,
     link: wrist_3_link, effort: 12, velocity: 360}
urdf: {root: base_link, root_rpy: [0, 0, 180], base: base_link_inertia, tool: tool0}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  qr: [180, 0, 0, 0, 90, 0]
