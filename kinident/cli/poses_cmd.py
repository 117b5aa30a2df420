"""`identify poses ROBOT`: choose an optimal set of poses for a measurement method.

Candidates are random valid poses (`--candidates N`, made by the method: on the constraint
manifold for contact and closed-loop methods) or a poses file (`--candidates-file`, used as
given; those outside --limits or --workspace are left out, with a note). Random candidates are
drawn within --limits and with their tips inside --workspace. The chosen poses come in
measuring order, a short joint-space tour from home (`--pose-order selection`: the candidates'
order). The chosen poses (`--poses-out`, in radians or with `--angles deg` in degrees) are a
poses file for `identify analyze --poses-file`; without it the report lists their joint values. The report (stdout or `--output`, as for every
command) compares them with random sets and the continuous bound. Both files are written
together at the end, or not at all.
"""
from __future__ import annotations

from dataclasses import replace

from ..design import CRITERIA, DEFAULT_CANDIDATES, ORDERS, Selection, criterion_curve, select_poses
from ..io import emit, poses_csv
from ..report import formats, render
from ..report.plots import selection_figures
from .arguments import (add_angles_argument, add_experiment_arguments, add_output_arguments, add_plots_argument,
                        checked_output, experiment_kwargs, plot_outputs, plots_folder)
from .progress import Progress, warn


def add_poses(sub) -> None:
    p = sub.add_parser("poses", help="choose an optimal set of poses (observability indices O1-O5)",
                       description="Choose --count poses of ROBOT for a measurement method from candidate "
                       "poses, maximising an observability index on the identifiable parameters; compare "
                       "with random sets and the continuous D-optimal bound (docs/observability.md).",
                       epilog="examples:\n  identify poses puma560 --method fixed-point --count 32 --poses-out poses.csv\n"
                       "  identify poses ur5 --method position --base free --tool free --count 60 --noise 20um "
                       "--limits q1=-170:170,q3=-90:45 --workspace 'z>=0.1' --workspace ball:0,0,0,0.8 "
                       "--angles deg --poses-out poses.csv --format html --output poses.html")
    add_experiment_arguments(p, poses=False, noise="", noise_help="also predict the accuracy after calibration "
                             "for the chosen and for random poses", cell=True)
    g = p.add_mutually_exclusive_group()
    g.add_argument("--candidates", type=int, metavar="N",
                   help=f"number of random valid candidate poses (default {DEFAULT_CANDIDATES}); refused when the "
                   "machine has not the memory for them")
    g.add_argument("--candidates-file", metavar="CSV", help="candidate poses (a poses file), used as given")
    c = p.add_mutually_exclusive_group()
    c.add_argument("--count", type=int, metavar="M", help="number of poses to choose (default: the method's)")
    c.add_argument("--min", action="store_true",
                   help="choose the smallest number of poses that gives the identifiable parameters full rank")
    p.add_argument("--criterion", choices=CRITERIA, default="O1", help="index to maximise (default O1)")
    p.add_argument("--pose-order", choices=ORDERS, default="tour",
                   help="order of the chosen poses: tour (default), a short joint-space path from home (the robot "
                   "file's first configuration, else zeros; nearest neighbour then 2-opt, the time max_j |Δq_j|/v_j "
                   "with the joints' velocity limits, else max_j |Δq_j|); selection: ascending candidate number")
    add_output_arguments(p, formats(Selection), output_help="write the report to this file instead of stdout")
    p.add_argument("--poses-out", metavar="CSV", help="write the chosen poses to this poses file (CSV: rad or m; "
                   "with --angles deg, degrees in columns named q1_deg), for identify analyze --poses-file or the robot")
    add_angles_argument(p, "of --candidates-file and --poses-out")
    add_plots_argument(p)
    p.set_defaults(run=run_poses)


def run_poses(args) -> int:
    report = checked_output(args, "output", others=("poses_out",))
    poses_out = checked_output(args, "poses_out", others=("output",), fmt="csv")
    folder = plots_folder(args)
    with Progress("identify poses") as progress:
        sel = select_poses(args.robot, count=args.count, minimum=args.min, poses=args.candidates,
                           poses_file=args.candidates_file, criterion=args.criterion, order=args.pose_order,
                           angles=args.angles, progress=progress, **experiment_kwargs(args))
    for w in sel.warnings:
        warn("poses", w)
    outputs = plot_outputs(folder, selection_figures(sel, criterion_curve(sel, seed=sel.seed)) if folder else {})
    if poses_out is not None:
        sel = replace(sel, poses_file=args.poses_out)
        degrees = sel.experiment.angle_columns() if args.angles == "deg" else ()
        outputs.append((poses_csv(sel.experiment.file_columns(), degrees), poses_out, False))
    outputs.append((render(sel, args.format), report, args.format == "json"))
    emit(outputs, args.ascii)
    return 0
