"""Arguments shared by the commands that build an experiment (analyze, poses, calibrate,
simulate): every option that changes the model is here once, so every command has it.

The method options are generated from each method's options dataclass: an option is added
once, its help says which methods use it, and its value goes to the front door as given, so
that the CLI and the Python API accept and reject the same things.
"""
from __future__ import annotations

import argparse
from dataclasses import fields
from pathlib import Path

from ..errors import InputError
from ..io.quantities import DEFAULT_PRIOR
from ..io import check_output, robot_path
from ..methods import METHODS, cli_name
from ..model import CONVENTIONS


def _option_fields() -> dict:
    """Option name -> (field of the first method that has it, [methods that use it])."""
    seen: dict = {}
    for m in METHODS.values():
        for f in fields(m.Options):
            seen.setdefault(f.name, (f, []))[1].append(m.name)
    return seen


OPTION_FIELDS = _option_fields()


# The files a run reads besides the robot (no output may name one of them); in an experiment
# file their paths are relative to the file's folder.
INPUT_FILES = ("poses_file", "candidates_file", "data", "validate")


def add_robot_arguments(p: argparse.ArgumentParser, config: bool = False) -> None:
    """ROBOT, --tip, --root, --convention; with `config`, ROBOT may come from --config instead."""
    robot_help = "a built-in robot name (any case), a robot YAML file or a URDF file"
    if config:
        p.add_argument("robot", metavar="ROBOT", nargs="?", help=f"{robot_help}; or robot: in --config")
        required(p, "robot")
    else:
        p.add_argument("robot", metavar="ROBOT", help=robot_help)
    p.add_argument("--tip", metavar="LINK", help="URDF: the link at the end of the chain (default: the only leaf)")
    p.add_argument("--root", metavar="LINK", help="URDF: the link at the start of the chain (default: the root)")
    p.add_argument("--convention", choices=CONVENTIONS, help="convert the robot first "
                   "(hayati replaces d by a rotation beta about y at parallel axes; urdf: joint placements)")


def required(p: argparse.ArgumentParser, dest: str) -> None:
    """`dest` is required, from the command line or the experiment file (checked after both)."""
    p.set_defaults(required_options=(*(p.get_default("required_options") or ()), dest))


def add_experiment_arguments(p: argparse.ArgumentParser, poses: bool = True, noise: str | None = None,
                             noise_help: str = "") -> None:
    """The experiment's options. `noise`: the command takes the measurement noise and the prior
    (--noise, with `noise` its default text or "" for none, and --errors)."""
    p.add_argument("--config", metavar="YAML", help="an experiment file: the robot, method, options, known parameters, "
                   "noise, data... as keys named after these options (docs/experiment-file.md); the command line "
                   "overrides it")
    add_robot_arguments(p, config=True)
    p.add_argument("--method", choices=list(METHODS), help="measurement method (default pose; closed-loop for a "
                   "robot file with loop: closed)")
    p.add_argument("--seed", type=int, default=0, help="random seed for poses (default 0)")
    p.add_argument("--fix", action="append", default=None, metavar="NAME=VALUE",
                   help="a known parameter, e.g. D6=0.1 or d6=0.1 (SI: m, rad); repeatable")
    p.add_argument("--gains", action="store_true", help="add joint gains k_i (θ = k·q + offset)")
    p.add_argument("--compliance", action="store_true",
                   help="add joint compliance under gravity c_i (rad per metre of gravity lever; docs/calibration.md)")
    if noise is not None:
        p.add_argument("--noise", default=noise or None, metavar="SIZE",
                       help=f"measurement noise per coordinate, e.g. 20um or 20um,0.005deg: {noise_help}"
                       + (f" (default {noise})" if noise else ""))
        p.add_argument("--errors", default=None, metavar="SIZES",
                       help=f"the prior: how far the real robot may be from nominal, per unit kind, e.g. "
                       f"1mm,0.1deg[,1e-4][,1urad/m] (default {DEFAULT_PRIOR})")
        p.add_argument("--repeatability", default=None, metavar="SIZE",
                       help="the robot's repeatability (RMS of its return error, e.g. 0.1mm): a floor of the predicted "
                       "accuracy (default: the robot file's defaults: repeatability, else 0)")
    if poses:
        g = p.add_mutually_exclusive_group()
        g.add_argument("--poses", type=int, help="number of random valid poses (default: the method's)")
        g.add_argument("--poses-file", metavar="CSV", help="CSV with q1..qn (rad or m), plus group/rod where "
                       "the method needs them")
    opts = p.add_argument_group("method options (each is used by the methods in brackets)")
    for name, (f, users) in OPTION_FIELDS.items():
        help_text = f"{f.metadata['help']} [{', '.join(users)}]"
        if f.metadata["flag"]:
            opts.add_argument(cli_name(name), dest=name, action="store_true", default=argparse.SUPPRESS,
                              help=help_text)
        else:
            opts.add_argument(cli_name(name), dest=name, metavar=f.metadata["metavar"], default=argparse.SUPPRESS,
                              help=help_text)


def add_plots_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("--plots", metavar="DIR", help="also write the plots as PNG files into DIR (created if missing; "
                   "needs matplotlib: pip install 'kinident[plots]')")


def plots_folder(args) -> Path | None:
    """The --plots folder, created if its parent exists; checked before the work starts."""
    if not getattr(args, "plots", None):
        return None
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise InputError("plots need matplotlib: pip install 'kinident[plots]'", "--plots") from None
    folder = Path(args.plots)
    if folder.exists() and not folder.is_dir():
        raise InputError("not a folder", f"--plots {args.plots}")
    if not folder.exists():
        if not (folder.parent if str(folder.parent) else Path(".")).is_dir():
            raise InputError("its parent folder does not exist", f"--plots {args.plots}")
        folder.mkdir()
    return folder


def plot_outputs(folder: Path | None, figures: dict) -> list:
    """`emit` outputs (PNG bytes, target, False) of {file stem: Figure} in the --plots folder, so
    that the plots are committed with the report: an error or Ctrl-C leaves none of them."""
    if folder is None:
        return []
    from ..report.plots import png_bytes

    return [(png_bytes(fig), check_output(str(folder / f"{stem}.png"), "--plots"), False)
            for stem, fig in figures.items()]


def add_output_arguments(p: argparse.ArgumentParser, formats=None, output_help: str | None = None) -> None:
    """--format (the result type's formats, the first the default), --output and --ascii."""
    if formats:
        p.add_argument("--format", choices=formats, default=formats[0],
                       help=f"output format (default {formats[0]})")
    p.add_argument("--output", metavar="FILE", help=output_help or "write to this file (atomically; never over an "
                   "input of the run) instead of stdout")
    p.add_argument("--ascii", action="store_true", help="ASCII only: marks o * @ x # =, Greek letters spelled out "
                   "(automatic on a terminal that cannot show ○ ● ◎ ×); JSON gets \\u escapes")


def inputs(args) -> list[tuple[str, str]]:
    """The files a run reads, as (option, path): the robot file (a built-in's too) and the poses
    or candidates file. No output may name one of them."""
    out = []
    robot = getattr(args, "robot", None)
    if robot is not None:
        path = robot_path(robot)
        if path is not None:
            out.append(("ROBOT", str(path)))
    for name in ("config", *INPUT_FILES):
        value = getattr(args, name, None)
        if value is not None:
            out.append(("--" + name.replace("_", "-"), value))
    return out


def checked_output(args, name: str = "output", others: tuple[str, ...] = ()):
    """`check_output` for the option `--NAME`, with the run's inputs and its other outputs."""
    option = "--" + name.replace("_", "-")
    other = [("--" + o.replace("_", "-"), getattr(args, o, None)) for o in others]
    return check_output(getattr(args, name, None), option, inputs=inputs(args), others=other)


def method_options(args) -> dict:
    """The method options the user gave (only those)."""
    return {name: getattr(args, name) for name in OPTION_FIELDS if hasattr(args, name)}


def experiment_kwargs(args) -> dict:
    """The front door's arguments (kinident.experiment) from parsed command-line arguments."""
    out = dict(method=args.method, options=method_options(args), fix=args.fix, seed=args.seed,
               convention=args.convention, gains=args.gains, compliance=args.compliance, tip=args.tip, root=args.root)
    if hasattr(args, "errors"):
        out.update(noise=args.noise, prior=args.errors, repeatability=args.repeatability)
    return out


__all__ = ["INPUT_FILES", "OPTION_FIELDS", "add_experiment_arguments", "add_output_arguments", "add_plots_argument",
           "add_robot_arguments", "checked_output", "experiment_kwargs", "inputs", "method_options", "plot_outputs",
           "plots_folder", "required"]
