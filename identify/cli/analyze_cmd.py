"""`identify analyze ROBOT --method M`: the ○ ● ◎ × table."""
from __future__ import annotations

import sys

from ..analysis import Analysis, analyze
from ..analysis.sweep import parse_counts
from ..io import check_output, write_bytes, write_text
from ..methods import experiment
from ..report import formats, render
from ..report.plots import analysis_figures, png_bytes
from .arguments import add_experiment_arguments, add_plots_argument, experiment_kwargs, plots_folder


def add_analyze(sub) -> None:
    p = sub.add_parser("analyze", help="which parameters can a method identify?",
                       description="Identifiability analysis: rank, SVD, relations, higher-order and profile "
                       "checks, causes. Prints the ○ ● ◎ × table of the reference tables "
                       "(docs/reference-tables.md).")
    add_experiment_arguments(p)
    p.add_argument("--order", help="incremental order: comma-separated parameter names (default table order)")
    p.add_argument("--no-profile", action="store_true", help="skip the nonlinear profile checks")
    p.add_argument("--sweep", metavar="N1,N2,...", help="also the rank against the number of poses: at the first "
                   "N1, N2, ... poses (default --poses: the largest)")
    p.add_argument("--format", choices=formats(Analysis), default="md",
                   help="md, csv, json, or html (one self-contained page with the plots)")
    p.add_argument("--output", help="write the report to this file (atomically) instead of stdout")
    add_plots_argument(p)
    p.set_defaults(run=run_analyze)


def run_analyze(args) -> int:
    check_output(args.output)
    folder = plots_folder(args)
    counts = parse_counts(args.sweep) if args.sweep is not None else None
    poses = counts[-1] if counts and args.poses is None and args.poses_file is None else args.poses
    exp = experiment(args.robot, poses=poses, poses_file=args.poses_file, **experiment_kwargs(args))
    if sys.stderr.isatty():
        print(f"analysing {exp.model.name} / {exp.method.name} with {exp.n_poses} poses…", file=sys.stderr)
    result = analyze(exp, order=args.order, profiles=not args.no_profile, sweep=counts)
    if folder is not None:
        for stem, fig in analysis_figures(result, result.sweep).items():
            write_bytes(png_bytes(fig), folder / f"{stem}.png", "--plots")
    write_text(render(result, args.format), args.output)
    if args.format != "md":
        for w in result.warnings:
            print(f"identify analyze: warning: {w}", file=sys.stderr)
    return 0
