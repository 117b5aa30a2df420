"""`identify simulate ROBOT --method M`: simulated measurements of a perturbed robot, or, with
--monte-carlo K, K trials of simulate → calibrate and their report."""
from __future__ import annotations


import numpy as np

from ..design import select_poses
from ..estimation import SOLVERS, MonteCarlo
from ..estimation import montecarlo
from ..estimation.data import data_text
from ..estimation.simulate import perturb, simulate
from ..estimation.trials import check_jobs
from ..errors import InputError
from ..io import emit
from ..io.quantities import DEFAULT_PRIOR, format_length
from ..methods import experiment
from ..report import formats, render
from ..report.plots import monte_carlo_figures
from .arguments import (add_experiment_arguments, add_output_arguments, add_plots_argument, checked_output,
                        experiment_kwargs, plot_outputs, plots_folder)
from .progress import Progress, say, warn
from .robot_output import check_robot_target, robot_text

NOISE = "20um"


def add_simulate(sub) -> None:
    p = sub.add_parser("simulate", help="simulate measurements of a perturbed robot (or Monte Carlo trials)",
                       description="Perturb ROBOT (each free parameter off by N(0, e²), e from --errors) and write "
                       "the data its method would measure, with --noise, in the format identify calibrate reads; "
                       "or, with --monte-carlo K, run K trials of simulate → calibrate and report accuracy, "
                       "convergence per solver and the predicted accuracy. See docs/calibration.md.",
                       epilog="examples:\n  identify simulate puma560 --method position --poses 100 --output data.csv "
                       "--truth truth.yaml\n"
                       "  identify simulate puma560 --method fixed-point --poses 32 --monte-carlo 200 --chosen --jobs 2")
    add_experiment_arguments(p, noise=NOISE, noise_help="added to the simulated measurements; the true robot's "
                             "errors are drawn from N(0, e²) with e from --errors", cell=True)
    p.add_argument("--angles", choices=("rad", "deg"), default="rad",
                   help="unit of the revolute joint columns written (deg: named q1_deg, read back exactly); a "
                   "--poses-file is read in radians unless its columns say q1_deg")
    p.add_argument("--truth", metavar="FILE", help="also write the true (perturbed) robot (YAML; a URDF for a URDF input)")
    p.add_argument("--monte-carlo", type=int, metavar="K", help="run K trials of simulate → calibrate")
    p.add_argument("--solver", action="append", choices=SOLVERS, default=None,
                   help="solvers compared in the trials (repeatable; default all four)")
    p.add_argument("--chosen", action="store_true", help="also measure poses chosen by identify poses (same count) "
                   "on the same trials")
    p.add_argument("--candidates", type=int, metavar="N", help="candidates for --chosen (default 1000)")
    p.add_argument("--jobs", type=int, metavar="N", help="with --monte-carlo: run the trials in N processes (default "
                   "1); the report is the same for any N")
    p.add_argument("--timings", action="store_true", help="with --monte-carlo: print the wall times on stderr (the "
                   "report has none, so that the same seed gives the same bytes)")
    add_output_arguments(p, formats(MonteCarlo), output_help="write the data (or the Monte Carlo report) to this file")
    add_plots_argument(p)
    p.set_defaults(run=run_simulate)


def run_simulate(args) -> int:
    if args.truth:
        check_robot_target(args.robot, args.truth, "--truth")
    target = checked_output(args, "output", others=("truth",), fmt=None if args.monte_carlo is not None else "csv")
    truth_target = checked_output(args, "truth", others=("output",))
    folder = plots_folder(args)
    exp = experiment(args.robot, poses=args.poses, poses_file=args.poses_file, **experiment_kwargs(args))
    errors, noise = exp.prior, exp.noise
    if args.monte_carlo is not None:
        return _monte_carlo(args, exp, target, folder)
    if folder is not None:
        raise InputError("only with --monte-carlo", "--plots")
    shared = getattr(args, "config_keys", {})  # an experiment file's solver or candidates serve its other commands
    for flag, name in ((args.solver, "--solver"), (args.chosen, "--chosen"), (args.candidates, "--candidates"),
                       (args.jobs, "--jobs"), (args.timings, "--timings")):
        if flag and name not in shared:
            raise InputError("only with --monte-carlo", name)
    rng = np.random.default_rng(np.random.SeedSequence([exp.seed, 6]))
    truth = perturb(exp, errors, rng)
    data_exp, obs = simulate(exp, truth, noise, rng, fixed_poses=args.poses_file is not None)
    outputs = [(data_text(data_exp, obs, args.angles), target, False)]
    if truth_target is not None:  # the robot that made the data, with its tracker frame and marker
        outputs.append((robot_text(exp, truth, args.robot, args.truth, tip=args.tip, root=args.root, frames=True,
                                   comment=f"true robot of identify simulate (errors {args.errors or DEFAULT_PRIOR}, "
                                   f"seed {exp.seed})", option="--truth"), truth_target, False))
    emit(outputs, args.ascii)
    if exp.repeatability:
        warn("simulate", f"the repeatability ({format_length(exp.repeatability)}) is not simulated: the true robot "
             "returns exactly to every pose; it enters the predicted accuracy only")
    return 0


def _monte_carlo(args, exp, target, folder) -> int:
    K = args.monte_carlo
    if K < 1 or K > 100_000:
        raise InputError(f"must be between 1 and 100000, got {K}", "--monte-carlo")
    if args.truth:
        raise InputError("not with --monte-carlo (every trial has its own true robot)", "--truth")
    solvers = args.solver or list(SOLVERS)
    jobs = check_jobs(1 if args.jobs is None else args.jobs)
    with Progress("identify simulate") as progress:
        chosen = None
        if args.chosen:
            if args.poses_file:
                raise InputError("give --chosen or a --poses-file of chosen poses, not both", "--chosen")
            progress("choosing poses")
            chosen = select_poses(exp.robot, exp.method, exp.options, count=exp.n_poses, poses=args.candidates,
                                  progress=progress, **{**exp.setup, "noise": None}).experiment
        elif args.poses_file:
            chosen, exp = exp, exp.with_random_poses(exp.n_poses)
        mc = montecarlo.run(exp, K, exp.prior, exp.noise, solvers, chosen, exp.seed, progress, jobs=jobs)
        plots = plot_outputs(folder, monte_carlo_figures(mc) if folder else {})
    emit([*plots, (render(mc, args.format), target, args.format == "json")], args.ascii)
    for w in mc.warnings[:5]:
        warn("simulate", w)
    if args.timings:
        fits = ", ".join(f"{r['poses']} {r['solver']} {1e3 * r['seconds_median']:.3g} ms" for r in mc.summary())
        say("simulate", "timings", f"{mc.seconds:.3g} s in all; median per fit: {fits}")
    return 0
