# Universal Robots UR10 (CB-series), standard DH as published by Universal Robots
# ("DH parameters for calculations of kinematics and dynamics", UR support article);
# the same numbers as Robotics Toolbox for Python 1.5.0, models.DH.UR10.
#
# Names, limits and ratings are Universal Robots' ROS description's (ur_description,
# UniversalRobots/Universal_Robots_ROS2_Description, config/ur10/joint_limits.yaml, from the
# UR10/CB3 user manual 3.13 and UR's "Max. joint torques" article): ±360° for every joint but the
# elbow, which ur_description limits to ±180° (the shoulder gets in its way beyond); 120°/s for the
# base and shoulder, 180°/s for the others; 330 N·m for the base and shoulder, 150 N·m for the
# elbow, 56 N·m for the wrists. A URDF written from this file has ur_description's frames (see
# ur5.yaml).
name: ur10
convention: dh
units: {length: m, angle: deg}
source: "Universal Robots, published DH parameters of the UR10; names and limits of ur_description"
joints:
  - {type: R, a: 0,       d: 0.1273,   alpha: 90,  theta: 0, limits: [-360, 360], name: shoulder_pan_joint,
     link: shoulder_link, effort: 330, velocity: 120}
  - {type: R, a: -0.612,  d: 0,        alpha: 0,   theta: 0, limits: [-360, 360], name: shoulder_lift_joint,
     link: upper_arm_link, effort: 330, velocity: 120}
  - {type: R, a: -0.5723, d: 0,        alpha: 0,   theta: 0, limits: [-180, 180], name: elbow_joint,
     link: forearm_link, effort: 150, velocity: 180}
  - {type: R, a: 0,       d: 0.163941, alpha: 90,  theta: 0, limits: [-360, 360], name: wrist_1_joint,
     link: wrist_1_link, effort: 56, velocity: 180}
  - {type: R, a: 0,       d: 0.1157,   alpha: -90, theta: 0, limits: [-360, 360], name: wrist_2_joint,
     link: wrist_2_link, effort: 56, velocity: 180}
  - {type: R, a: 0,       d: 0.0922,   alpha: 0,   theta: 0, limits: [-360, 360], name: wrist_3_joint,
     link: wrist_3_link, effort: 56, velocity: 180}
urdf: {root: base_link, root_rpy: [0, 0, 180], base: base_link_inertia, tool: tool0}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  qr: [180, 0, 0, 0, 90, 0]
