"""`identify analyze ROBOT --method M`: the ○ ● ◎ × table."""
from __future__ import annotations

import inspect

from ..analysis import Analysis, analyze
from ..io import emit
from ..methods import experiment
from ..report import formats, render
from .arguments import add_experiment_arguments, add_output_arguments, checked_output, experiment_kwargs
from .progress import Progress, warn

# `analyze(progress=...)` lands with the analysis' chunked rewrite; until then the poses'
# making and reading report progress, the analysis itself does not.
_ANALYZE_TAKES_PROGRESS = "progress" in inspect.signature(analyze).parameters


def add_analyze(sub) -> None:
    p = sub.add_parser("analyze", help="which parameters can a method identify?",
                       description="Identifiability analysis: rank, SVD, relations, higher-order and profile "
                       "checks, causes. Prints the ○ ● ◎ × table of the reference tables "
                       "(docs/reference-tables.md).")
    add_experiment_arguments(p)
    p.add_argument("--order", help="incremental order: comma-separated parameter names (default table order)")
    p.add_argument("--no-profile", action="store_true", help="skip the nonlinear profile checks")
    add_output_arguments(p, formats(Analysis))
    p.set_defaults(run=run_analyze)


def run_analyze(args) -> int:
    target = checked_output(args)
    with Progress("identify analyze") as progress:
        exp = experiment(args.robot, poses=args.poses, poses_file=args.poses_file, progress=progress,
                         **experiment_kwargs(args))
        progress(f"analysing {exp.model.name} / {exp.method.name} with {exp.n_poses:,} poses")
        more = {"progress": progress} if _ANALYZE_TAKES_PROGRESS else {}
        result = analyze(exp, order=args.order, profiles=not args.no_profile, **more)
    emit([(render(result, args.format), target, args.format == "json")], args.ascii)
    if args.format != "md":  # Markdown has them in the report
        for w in result.warnings:
            warn("analyze", w)
    return 0
