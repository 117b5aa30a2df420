"""Options shared by every command that applies a measurement method (analyze, poses)."""
from __future__ import annotations

import argparse

import numpy as np

from ..errors import InputError
from ..methods import METHODS, get_method


def add_method_arguments(p: argparse.ArgumentParser, poses: bool = True) -> None:
    p.add_argument("robot", metavar="ROBOT", help="a built-in robot name or a robot YAML file")
    p.add_argument("--method", default="pose", choices=list(METHODS), help="measurement method (default pose)")
    p.add_argument("--convention", choices=["dh", "mdh", "hayati"], help="convert the robot first "
                   "(hayati replaces d by a rotation beta about y at parallel axes)")
    p.add_argument("--seed", type=int, default=0, help="random seed for poses (default 0)")
    p.add_argument("--fix", action="append", default=[], metavar="NAME=VALUE",
                   help="a known parameter, e.g. D6=0.1 or d6=0.1 (SI: m, rad); repeatable")
    p.add_argument("--gains", action="store_true", help="add joint gains k_i (θ = k·q + offset)")
    if poses:
        g = p.add_mutually_exclusive_group()
        g.add_argument("--poses", type=int, help="number of random valid poses (default: the method's)")
        g.add_argument("--poses-file", help="CSV with q1..qn (rad or m), plus group/rod where needed")
    seen: set[str] = set()
    for m in METHODS.values():  # method options, each added once (several methods share --rod)
        grp = argparse.ArgumentParser(add_help=False)
        m.add_options(grp)
        for action in grp._actions:
            if action.dest in seen:
                continue
            seen.add(action.dest)
            p._add_action(action)


def method_options(args) -> dict:
    keys = ("point", "points", "rod", "rods", "measure", "base", "plane", "plane_known", "placement", "handle", "tool")
    return {k: getattr(args, k, None) for k in keys}


def parse_fix(items: list[str], names) -> dict[str, float]:
    """'D6=0.1' or 'd6=0.1' -> {'d6': 0.1}; the notes' symbols (A0, α0, θ1) are accepted."""
    from ..report.symbols import symbol

    by_symbol = {symbol(nm): nm for nm in names}
    out = {}
    for item in items:
        if "=" not in item:
            raise InputError("expected NAME=VALUE", f"--fix {item}")
        key, val = (t.strip() for t in item.split("=", 1))
        name = key if key in names else by_symbol.get(key)
        if name is None:
            raise InputError(f"unknown parameter {key!r}", f"--fix {item}")
        try:
            out[name] = float(val)
        except ValueError:
            raise InputError("value must be a number (SI)", f"--fix {item}") from None
        if not np.isfinite(out[name]):
            raise InputError("value must be finite", f"--fix {item}")
    return out


def prepare_setup(args, with_poses: bool = True):
    """Robot + method + options (+ poses from --poses/--poses-file) -> Setup."""
    from ..robot_file import load_robot

    robot = load_robot(args.robot)
    if args.convention and args.convention != robot.convention:
        from ..conventions import convert

        robot = convert(robot, args.convention)
    if args.gains:
        robot = robot.with_families("gains")
    method = get_method(args.method)
    setup = method.prepare(robot, method_options(args))
    fixes = parse_fix(args.fix, setup.names)
    if fixes:
        setup.robot = setup.robot.with_values({k: v for k, v in fixes.items() if not k.startswith("k")})
        setup.fixed.update(fixes)
    if not with_poses:
        return setup
    if getattr(args, "poses_file", None):
        return attach_poses_file(setup, args.poses_file)
    count = method.default_poses if args.poses is None else args.poses
    if count < method.min_poses:
        raise InputError(f"too few poses: {count}; the {method.name} method needs at least {method.min_poses}",
                         "--poses")
    return method.make_poses(setup, count, np.random.default_rng(args.seed))


def attach_poses_file(setup, path: str):
    from ..poses.files import read_poses

    robot, method = setup.robot, setup.method
    optional = tuple(i for i, j in enumerate(robot.joints) if j.passive)
    Q, cols = read_poses(path, robot.n, method.needs_columns, optional)
    if len(Q) < method.min_poses:
        raise InputError(f"too few poses: {len(Q)}; the {method.name} method needs at least {method.min_poses}", path)
    lim = robot.limits
    for r, q in enumerate(Q, start=2):  # a reading outside the limits is a typo or wrong units
        bad = np.flatnonzero((q < lim[:, 0] - 1e-9) & (q > -np.inf) | (q > lim[:, 1] + 1e-9))
        bad = [b for b in bad if not robot.joints[b].passive]
        if bad:
            raise InputError(f"q{bad[0] + 1} = {q[bad[0]]:g} is outside the joint limits "
                             f"[{lim[bad[0], 0]:g}, {lim[bad[0], 1]:g}] (radians or metres)", f"{path}: row {r}")
    return method.with_poses(setup, Q, cols.get("group"), cols.get("rod"))
