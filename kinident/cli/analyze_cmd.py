"""`identify analyze ROBOT --method M`: the ○ ● ◎ × table."""
from __future__ import annotations

from ..analysis import Analysis, analyze
from ..analysis.sweep import parse_counts
from ..io import emit
from ..methods import experiment
from ..report import formats, render
from .arguments import (add_angles_argument, add_experiment_arguments, add_output_arguments, add_plots_argument,
                        checked_output, experiment_kwargs, plot_outputs, plots_folder)
from .progress import Progress, warn_unless_shown


def add_analyze(sub) -> None:
    p = sub.add_parser("analyze", help="which parameters can a method identify?",
                       description="Identifiability analysis: rank, SVD, relations, higher-order test, the "
                       "finite-move checks of the estimated set, completeness, causes. Prints the ○ ● ◎ × table of "
                       "the reference tables (docs/reference-tables.md; docs/analysis.md says how it decides).",
                       epilog="examples:\n  identify analyze puma560 --method fixed-point\n"
                       "  identify analyze robot.urdf --tip marker --method position --base free --tool free "
                       "--format html --output report.html")
    add_experiment_arguments(p, cell=True)
    add_angles_argument(p, "of --poses-file")
    p.add_argument("--order", help="incremental order: comma-separated parameter names (default table order)")
    p.add_argument("--no-profile", action="store_true",
                   help="skip the finite-move checks of the estimated set (question 2 of docs/analysis.md)")
    p.add_argument("--sweep", metavar="N1,N2,...", help="also the rank against the number of poses: at the first "
                   "N1, N2, ... poses (default --poses: the largest)")
    add_output_arguments(p, formats(Analysis))
    add_plots_argument(p)
    p.set_defaults(run=run_analyze)


def run_analyze(args) -> int:
    target = checked_output(args)
    folder = plots_folder(args)
    counts = parse_counts(args.sweep) if args.sweep is not None else None
    poses = counts[-1] if counts and args.poses is None and args.poses_file is None else args.poses
    with Progress("identify analyze") as progress:
        exp = experiment(args.robot, poses=poses, poses_file=args.poses_file, angles=args.angles, progress=progress,
                         **experiment_kwargs(args))
        progress(f"analysing {exp.model.name} / {exp.method.name} with {exp.n_poses:,} poses")
        result = analyze(exp, order=args.order, profiles=not args.no_profile, sweep=counts, progress=progress)
        if folder:  # the plots' module (matplotlib, the selection's indices) only when asked for
            from ..report.plots import analysis_figures
        plots = plot_outputs(folder, analysis_figures(result, result.sweep) if folder else {})
    emit([*plots, (render(result, args.format), target, args.format == "json")], args.ascii)
    warn_unless_shown("analyze", result.warnings, args.format, target)
    return 0
