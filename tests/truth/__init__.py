"""An independent truth for judging `identify calibrate` (issue 15): plain-numpy kinematics,
true robots, the methods' physics, their data files, and the scoring of a calibrated robot.
It shares no code with kinident's kinematics; it talks to the tool only through its files and
its command line (and, for the fallback prediction, the tool's own covariance prediction).

    kin          rot/trans/link_matrix/chain (MDH: Craig, DH: Paul), frame, rpy, quaternion, kabsch
    arms         Arm (fk, tip, names, values, with_values), read_robot, robot_text/write_robot,
                 random_arm, perturb
    methods      loop_frame/loop_closure (the door-hinge loop), contact_tips, true_residual
    ik           newton (batched damped Newton, central-difference Jacobian), sample
    places       choose_point, choose_plane, choose_placement (settings chosen on the nominal arm)
    experiments  make_setup (nominal + errors + environment), measure (the data), data_csv
    run          evaluate (identify calibrate, the calibrated robot read back, scored), score,
                 scale_of, largest_correction, predict_covariance, predict_with_poses
    cases        Case, generic_cases, ISSUE_ROWS, verdict (the issue's requirements), brief, fmt
"""
