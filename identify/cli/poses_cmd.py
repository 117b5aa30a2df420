"""`identify poses ROBOT`: choose an optimal set of poses for a measurement method.

Candidates are random valid poses (`--candidates N`, made by the method: on the constraint
manifold for contact and closed-loop methods) or a poses file (`--candidates-file`, used as
given). The chosen poses (`--output`) are a poses file for `identify analyze --poses-file`;
the summary (stdout or `--summary`) compares them with random sets and the continuous bound.
"""
from __future__ import annotations

import sys

from ..design import CRITERIA, DEFAULT_CANDIDATES, Selection, criterion_curve, select_poses
from ..io import check_output, poses_csv, write_bytes, write_text
from ..report import formats, render
from ..report.plots import png_bytes, selection_figures
from .arguments import add_experiment_arguments, add_plots_argument, experiment_kwargs, plots_folder
from .progress import Progress


def add_poses(sub) -> None:
    p = sub.add_parser("poses", help="choose an optimal set of poses (observability indices O1-O5)",
                       description="Choose --count poses of ROBOT for a measurement method from candidate "
                       "poses, maximising an observability index on the identifiable parameters; compare "
                       "with random sets and the continuous D-optimal bound.")
    add_experiment_arguments(p, poses=False)
    g = p.add_mutually_exclusive_group()
    g.add_argument("--candidates", type=int, metavar="N",
                   help=f"number of random valid candidate poses (default {DEFAULT_CANDIDATES})")
    g.add_argument("--candidates-file", metavar="CSV", help="candidate poses (a poses file), used as given")
    c = p.add_mutually_exclusive_group()
    c.add_argument("--count", type=int, metavar="M", help="number of poses to choose (default: the method's)")
    c.add_argument("--min", action="store_true",
                   help="choose the smallest number of poses that gives the identifiable parameters full rank")
    p.add_argument("--criterion", choices=CRITERIA, default="O1", help="index to maximise (default O1)")
    p.add_argument("--format", choices=formats(Selection), default="md", help="summary format (default md)")
    p.add_argument("--output", metavar="CSV", help="write the chosen poses to this poses file")
    p.add_argument("--summary", metavar="FILE", help="write the summary to this file instead of stdout")
    add_plots_argument(p)
    p.add_argument("--noise", metavar="SIZE", help="also predict the accuracy after calibration at this measurement "
                   "noise (e.g. 20um, or 20um,0.005deg), for the chosen and for random poses")
    p.set_defaults(run=run_poses)


def run_poses(args) -> int:
    check_output(args.summary, "--summary")
    check_output(args.output)
    folder = plots_folder(args)
    with Progress("identify poses") as progress:
        sel = select_poses(args.robot, count=args.count, minimum=args.min, candidates=args.candidates,
                           candidates_file=args.candidates_file, criterion=args.criterion, progress=progress,
                           noise=args.noise, **experiment_kwargs(args))
    for w in sel.warnings:
        print(f"identify poses: warning: {w}", file=sys.stderr)
    if args.output:
        write_text(poses_csv(sel.experiment.file_columns()), args.output)
    if folder is not None:
        for stem, fig in selection_figures(sel, criterion_curve(sel, seed=sel.seed)).items():
            write_bytes(png_bytes(fig), folder / f"{stem}.png", "--plots")
    write_text(render(sel, args.format), args.summary, "--summary")
    return 0
