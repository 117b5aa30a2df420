"""`identify analyze ROBOT --method M`: the ○ ● ◎ × table."""
from __future__ import annotations

import sys

from ..analysis import Analysis, analyze
from ..io import check_output, write_text
from ..methods import experiment
from ..report import formats, render
from .arguments import add_experiment_arguments, experiment_kwargs


def add_analyze(sub) -> None:
    p = sub.add_parser("analyze", help="which parameters can a method identify?",
                       description="Identifiability analysis: rank, SVD, relations, higher-order and profile "
                       "checks, causes. Prints the ○ ● ◎ × table of the reference tables "
                       "(docs/reference-tables.md).")
    add_experiment_arguments(p)
    p.add_argument("--order", help="incremental order: comma-separated parameter names (default table order)")
    p.add_argument("--no-profile", action="store_true", help="skip the nonlinear profile checks")
    p.add_argument("--format", choices=formats(Analysis), default="md")
    p.add_argument("--output", help="write the report to this file (atomically) instead of stdout")
    p.set_defaults(run=run_analyze)


def run_analyze(args) -> int:
    check_output(args.output)
    exp = experiment(args.robot, poses=args.poses, poses_file=args.poses_file, **experiment_kwargs(args))
    if sys.stderr.isatty():
        print(f"analysing {exp.model.name} / {exp.method.name} with {exp.n_poses} poses…", file=sys.stderr)
    result = analyze(exp, order=args.order, profiles=not args.no_profile)
    write_text(render(result, args.format), args.output)
    if args.format != "md":
        for w in result.warnings:
            print(f"identify analyze: warning: {w}", file=sys.stderr)
    return 0
