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
from ..io import check_new_folder, check_output, robot_path
from ..io.quantities import DEFAULT_PRIOR
from ..methods import METHODS, cli_name
from ..model import CONVENTIONS
from ..report.plot_base import FIGURE_STEMS, png_bytes

# Every file a run writes, by option: each is checked against the run's inputs and against the
# others before the work starts (`checked_output`, `plots_folder`).
OUTPUT_OPTIONS = ("output", "output_robot", "poses_out", "truth")
PLOT_FILES = {"analyze": FIGURE_STEMS["analysis"], "poses": FIGURE_STEMS["selection"],
              "calibrate": FIGURE_STEMS["calibration"], "simulate": FIGURE_STEMS["monte_carlo"]}
# What a file's suffix says it holds: an output named for another format is refused.
SUFFIXES = {"md": (".md", ".markdown"), "csv": (".csv",), "json": (".json",), "html": (".html", ".htm"),
            "yaml": (".yaml", ".yml"), "urdf": (".urdf",), "png": (".png",)}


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
INPUT_FILES = ("poses_file", "candidates_file", "data", "validate", "task_poses")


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
                             noise_help: str = "", cell: bool = False) -> None:
    """The experiment's options. `noise`: the command takes the measurement noise and the prior
    (--noise, with `noise` its default text or "" for none, and --errors). `cell`: the command
    draws poses, within --limits and --workspace."""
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
        p.add_argument("--task-poses", default=None, metavar="CSV",
                       help="a poses file (q1..qn, rad or m; other columns skipped): judge the predicted accuracy "
                       "at these configurations, the robot's task, instead of random ones within the limits")
    if cell:
        add_cell_arguments(p)
    if poses:
        g = p.add_mutually_exclusive_group()
        g.add_argument("--poses", type=int, help="number of random valid poses (default: the method's)")
        g.add_argument("--poses-file", metavar="CSV", help="CSV with q1..qn (rad or m; q1_deg: degrees), plus "
                       "group/rod where the method needs them")
    opts = p.add_argument_group("method options (each is used by the methods in brackets)")
    for name, (f, users) in OPTION_FIELDS.items():
        help_text = f"{f.metadata['help']} [{', '.join(users)}]"
        if f.metadata["flag"]:
            opts.add_argument(cli_name(name), dest=name, action="store_true", default=argparse.SUPPRESS,
                              help=help_text)
        else:
            opts.add_argument(cli_name(name), dest=name, metavar=f.metadata["metavar"], default=argparse.SUPPRESS,
                              help=help_text)


def add_cell_arguments(p: argparse.ArgumentParser) -> None:
    """--limits and --workspace: the cell the poses are drawn in (kinident/methods/cell.py)."""
    p.add_argument("--limits", action="append", default=None, metavar="JOINT=LO:HI,...",
                   help="joint limits of the cell, within the robot's own (a URDF's <limit>, a robot file's limits:), "
                   "e.g. q1=-170:170,elbow_joint=-90:45; JOINT is q1..qn or a joint name; values in the robot "
                   "file's units (a built-in or YAML robot: its units, deg and m by default; a URDF: rad and m) "
                   "unless a bound carries deg, rad, mm or m (q1=-3:3rad); poses are drawn within them; repeatable")
    p.add_argument("--workspace", action="append", default=None, metavar="CONSTRAINT",
                   help="where the measured tip may be, in the base (tracker) frame: box:xmin,xmax,ymin,ymax,zmin,zmax, "
                   "ball:cx,cy,cz,r or an inequality in x, y, z such as z>=0.1, x+y<=1.2, -0.5<=x<=0.5, "
                   "0.5x-y<=300mm; metres unless a unit is given (a unit on the last value applies to all); "
                   "repeatable: every one must hold; poses are drawn by rejection")


def add_angles_argument(p: argparse.ArgumentParser, what: str) -> None:
    """--angles rad|deg: the unit of the revolute joint columns `what` (columns named q1_deg or
    q1_rad say their own)."""
    p.add_argument("--angles", choices=("rad", "deg"), default="rad",
                   help=f"unit of the revolute joint columns {what} (default rad; columns named q1_deg or q1_rad "
                   "say their own unit)")


def add_plots_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("--plots", metavar="DIR", help="also write the plots as PNG files into DIR (created, if missing, "
                   "when the report is written; needs matplotlib: pip install 'kinident[plots]')")


def plots_folder(args) -> dict | None:
    """{file stem: Target} of every plot the run may write into --plots DIR, checked before the
    work starts as `--output` is: never over an input or another output (a link to one
    included). A missing DIR is made only when the plots are committed, with the report."""
    if not getattr(args, "plots", None):
        return None
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise InputError("plots need matplotlib: pip install 'kinident[plots]'", "--plots") from None
    stems = PLOT_FILES[args.command]
    targets = check_new_folder(args.plots, [f"{stem}.png" for stem in stems], "--plots", inputs=inputs(args),
                               others=_outputs(args, but="plots"))
    return dict(zip(stems, targets))


def plot_outputs(folder: dict | None, figures: dict) -> list:
    """`emit` outputs (PNG bytes, target, False) of {file stem: Figure}, to the targets
    `plots_folder` checked, so that the plots are committed with the report: an error or a
    signal leaves none of them (and no new folder)."""
    if folder is None:
        return []
    unknown = sorted(set(figures) - set(folder))
    if unknown:  # ours: report/plots.py's FIGURE_STEMS must list every stem
        raise RuntimeError(f"plot {unknown[0]!r} was not checked before the work")
    return [(png_bytes(fig), folder[stem], False) for stem, fig in figures.items()]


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


def _outputs(args, but: str | None = None) -> list[tuple[str, str]]:
    """The run's outputs as (option, path), but `but`: the output options given, the --plots
    folder and the plots that may be written there."""
    out = [("--" + o.replace("_", "-"), getattr(args, o)) for o in OUTPUT_OPTIONS
           if o != but and getattr(args, o, None) is not None]
    folder = getattr(args, "plots", None)
    if folder and but != "plots":
        out.append(("--plots", folder))
        out += [("--plots", str(Path(folder) / f"{stem}.png")) for stem in PLOT_FILES.get(args.command, ())]
    return out


def checked_output(args, name: str = "output", others: tuple[str, ...] = (), fmt: str | None = None,
                   strict: bool = False):
    """`check_output` for the option `--NAME`, with the run's inputs and all its other outputs
    (`others` is kept for the callers that name them; every output option is checked anyway).
    `fmt`: what the file holds (default --format for --output); a name whose
    suffix says another format is refused, and with `strict` a name without `fmt`'s suffix."""
    option = "--" + name.replace("_", "-")
    target = check_output(getattr(args, name, None), option, inputs=inputs(args), others=_outputs(args, but=name))
    chosen = fmt is None and name == "output"  # the format is --format's
    if chosen:
        fmt = getattr(args, "format", None)
    if target is not None and not target.special and fmt is not None:
        _check_suffix(target.path, fmt, f"{option} {target.path}", strict, chosen)
    return target


def _check_suffix(path: str, fmt: str, where: str, strict: bool, chosen: bool) -> None:
    suffix = Path(path).suffix.lower()
    said = next((f for f, sx in SUFFIXES.items() if suffix in sx), None)
    wanted = SUFFIXES.get(fmt, ())
    if (said is not None and said != fmt) or (strict and suffix not in wanted):
        also = f" or give --format {said}" if chosen and said in ("md", "csv", "json") else ""
        named = f"its name says {said}" if said is not None else "its name has no " + " or ".join(wanted)
        raise InputError(f"this output is {fmt} but {named}; name it *{wanted[0]}{also}", where)


def method_options(args) -> dict:
    """The method options the user gave (only those)."""
    return {name: getattr(args, name) for name in OPTION_FIELDS if hasattr(args, name)}


def experiment_kwargs(args) -> dict:
    """The front door's arguments (kinident.experiment) from parsed command-line arguments."""
    out = dict(method=args.method, options=method_options(args), fix=args.fix, seed=args.seed,
               convention=args.convention, gains=args.gains, compliance=args.compliance, tip=args.tip, root=args.root)
    if hasattr(args, "errors"):
        out.update(noise=args.noise, prior=args.errors, repeatability=args.repeatability, task_poses=args.task_poses)
    if hasattr(args, "limits"):
        out.update(limits=args.limits, workspace=args.workspace)
    return out


__all__ = ["INPUT_FILES", "OPTION_FIELDS", "OUTPUT_OPTIONS", "PLOT_FILES", "SUFFIXES", "add_angles_argument",
           "add_cell_arguments", "add_experiment_arguments", "add_output_arguments", "add_plots_argument",           "add_robot_arguments", "checked_output", "experiment_kwargs", "inputs", "method_options", "plot_outputs",
           "plots_folder", "required"]
