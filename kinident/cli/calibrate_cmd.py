"""`identify calibrate ROBOT --method M --data CSV`: the calibrated robot and its report."""
from __future__ import annotations

import sys

from ..estimation import LOSSES, SOLVERS, Calibration, calibrate
from ..estimation.calibrate import K_SIGMA
from ..io import emit
from ..report import formats, render
from ..report.plots import calibration_figures
from .arguments import (add_angles_argument, add_experiment_arguments, add_output_arguments, add_plots_argument,
                        checked_output, experiment_kwargs, plot_outputs, plots_folder, required)
from .progress import Progress, warn_unless_shown
from .robot_output import check_robot_target, robot_text


def add_calibrate(sub) -> None:
    p = sub.add_parser("calibrate", help="calibrate a robot from measured data",
                       description="Estimate the parameters the analysis finds identifiable at the data's poses "
                       "(◎ regrouped onto their kept partner, × nominal, ● with --include-weak, --fix known) and "
                       "the method's unknowns, from a data CSV (q1..qn, the method's group/rod, and x,y,z[,qx,qy,qz,"
                       "qw] for position/pose), SI units. See docs/calibration.md.",
                       epilog="examples:\n  identify calibrate puma560 --method position --data data.csv --holdout 0.3 "
                       "--output-robot cal.yaml\n"
                       "  identify calibrate ur5 --method position --base free --tool free --data data.csv "
                       "--output-robot ur5-cal.urdf --marker")
    add_experiment_arguments(p, poses=False, noise="", noise_help="weights rotation against position rows and sets "
                             "the robust loss's scale (default: estimated from the residual)")
    p.add_argument("--data", metavar="CSV", help="the measured data (required; with --config it keeps the file's "
                   "column mapping)")
    required(p, "data")
    add_angles_argument(p, "of --data and --validate")
    p.add_argument("--solver", choices=SOLVERS, default="lm", help="lm (default), gn, sr-nakamura, sr-kelmar")
    p.add_argument("--loss", choices=LOSSES, default="linear", help="robust loss (default linear)")
    p.add_argument("--include-weak", action="store_true", help="also estimate the ● weak parameters")
    v = p.add_mutually_exclusive_group()
    v.add_argument("--holdout", type=float, metavar="F", help="hold out this fraction of the poses (e.g. 0.3)")
    v.add_argument("--validate", metavar="CSV", help="separately measured validation data (same columns)")
    p.add_argument("--k-sigma", type=float, default=K_SIGMA, metavar="K",
                   help=f"poses whose residual exceeds K·σ are outliers (default {K_SIGMA:g})")
    p.add_argument("--drop-outliers", action="store_true", help="remove the outliers and refit")
    p.add_argument("--output-robot", metavar="FILE", help="write the calibrated robot: a robot YAML file (same schema "
                   "and units) or a URDF (.urdf; a URDF input is written back with corrected joint origins)")
    p.add_argument("--marker", action="store_true", help="also write the fitted measurement frames into the URDF "
                   "of --output-robot: the base frame as a link 'tracker', the measured point at the tip (a URDF "
                   "input) or as a link 'marker' on the tool link")
    p.add_argument("--per-pose", action="store_true", help="list every pose's residuals in the report (md, html); "
                   "by default the 10 largest and a histogram (csv and json always have every pose)")
    add_output_arguments(p, formats(Calibration), output_help="write the report to this file instead of stdout")
    add_plots_argument(p)
    p.add_argument("-v", "--verbose", action="store_true", help="print the solver's iteration log on stderr")
    p.set_defaults(run=run_calibrate)


def run_calibrate(args) -> int:
    check_robot_target(args.robot, args.output_robot, "--output-robot", args.marker)
    target = checked_output(args, "output", others=("output_robot",))
    robot_target = checked_output(args, "output_robot", others=("output",))
    folder = plots_folder(args)
    log = (lambda line: print(line, file=sys.stderr)) if args.verbose else None
    with Progress("identify calibrate") as progress:
        cal = calibrate(args.robot, args.data, angles=args.angles, solver=args.solver, loss=args.loss,
                        include_weak=args.include_weak, holdout=args.holdout, validate=args.validate,
                        k_sigma=args.k_sigma, drop_outliers=args.drop_outliers, log=log, progress=progress,
                        **experiment_kwargs(args))
        outputs = plot_outputs(folder, calibration_figures(cal) if folder else {})
    if robot_target is not None:
        text = robot_text(cal.experiment, cal.values, args.robot, args.output_robot, tip=args.tip, root=args.root,
                          frames=args.marker, comment=f"calibrated by identify calibrate from {args.data} "
                          f"({cal.experiment.method.name}, {cal.result.solver})")
        outputs.append((text, robot_target, False))
    outputs.append((render(cal, args.format, per_pose=args.per_pose), target, args.format == "json"))
    emit(outputs, args.ascii)
    warn_unless_shown("calibrate", cal.warnings, args.format, target)
    return 0

