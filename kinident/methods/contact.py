"""What the point-contact methods share (fixed-point, multi-point, multi-rod): tips that touch
unknown points, with probe rods along the last z axis.

Residual per pose: tip(q, rod) − point[group], 3 rows in metres. The unknowns are the points'
coordinates. A pose's `group` says which point it touches, its `rod` how much longer its rod
is than the first one (the model's d_n already holds the first rod).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..errors import InputError
from ..kinematics import solve_ik, tool_pose
from ..model import Family, Unit
from ..model.parameters import method_parameter
from .base import Method, MethodModel
from .checks import mismatch, point_spread
from .defaults import derived_note, point_for, points_for, workspace

ROD_MATCH = 1e-9  # m: a poses file's rod equals a given rod within this (17-digit files are exact)

NOTES_POINT = (0.6, -0.4, 0.3)  # the reference tables' point, metres (docs/reference-tables.md)
ROD_HELP = ("probe rod length along the last z axis, m (default: the robot file's `defaults: rod`, else none: the "
            "tip is the robot's own tool point); known (a known length can fix the scale)")


def rod_of(options, robot) -> tuple[float, str]:
    """The probe rod (m) and where it comes from: --rod, the robot file's `defaults: rod`, or
    none (0: the tip is the robot's own tool point). A rod is never assumed: a robot file whose
    d_n already reaches the tip would come back scaled by (d_n + rod)/d_n."""
    if options.rod is not None:
        return float(options.rod), "--rod"
    if robot.defaults.get("rod") is not None:
        return float(robot.defaults["rod"]), "the robot file"
    return 0.0, "none"


def tip_text(model, rod: float, origin: str) -> str:
    """One line: where the contact tip is (reports state it first)."""
    dn = last_d(model)
    tool = model.tool_xyz
    at = (f"the tool point ({', '.join(f'{v:g}' for v in tool)}) m of the last frame" if any(tool)
          else "the last frame's origin")
    if rod == 0.0:
        why = "no probe rod (the robot file declares none; --rod adds one)" if origin == "none" else "no probe rod"
        return f"{at}, {dn.symbol} = {model.joints[-1].d:g} m: {why}"
    return (f"{at} with {dn.symbol} = {model.joints[-1].d:g} m, of it the probe rod {rod:g} m along the last joint "
            f"axis (from {origin})")


def last_d(robot):
    """The record of d_n, the offset along the last joint axis (None for a Hayati last row)."""
    return next((p for p in robot.parameters if p.family is Family.D and p.joint == robot.n), None)


def with_rod(robot, rod: float):
    """The robot with a probe rod of length `rod` added along its last z axis (to d_n)."""
    dn = last_d(robot)
    if robot.convention == "urdf":
        raise InputError("a robot in URDF placements has no d_n to carry the rod along its last axis: convert it "
                         "first (--convention mdh or --convention hayati)", "--rod")
    if dn is None:
        raise InputError(f"the probe rod ({rod:g} m) runs along the last joint axis as an offset d_n, and "
                         f"{robot.name}'s last row is a Hayati row (β instead of d): use --convention mdh", "--rod")
    if robot.joints[-1].type != "R":
        raise InputError(f"the probe rod ({rod:g} m) needs a revolute last joint (it extends d_n, the joint "
                         "variable of a prismatic one)", "--rod")
    return robot.with_values({dn.name: robot.joints[-1].d + rod})


def rod_off(model, rod: float):
    """The model with its tool point `rod` back along the last joint axis: the robot's own tool
    point, the probe rod that `with_rod` put into d_n taken off again."""
    if not rod:
        return model
    x, y, z = model.tool_xyz
    return replace(model, tool_xyz=(x, y, z - rod))


def split(count: int, parts: int) -> list[int]:
    base, extra = divmod(count, parts)
    return [base + (k < extra) for k in range(parts)]


class PointContact(Method):
    """Base of the point-contact methods. Subclasses say which points and rods (`contacts`)."""

    measures = "joint readings while the tip touches unknown fixed points"
    rotation_rows = False
    default_poses = 32  # in all; the reference tables' 32 angle sets

    point_option = "--point"  # the option that names the touched point(s)

    def contacts(self, robot, options) -> tuple[list, list, bool, str]:
        """(points, rods, rod known, where the rods come from) for these options on this robot;
        points None when neither the options nor the robot file give them (then they are derived
        from the workspace)."""
        raise NotImplementedError

    def model(self, robot, options) -> MethodModel:
        points, rods, rod_known, rod_from = self.contacts(robot, options)
        model = with_rod(robot, rods[0])
        derived = points is None
        if derived:
            deltas = tuple(float(r - rods[0]) for r in rods)
            found = point_for(model, deltas) if self.point_option == "--point" else points_for(model)
            if found is None:
                with_rods = f"the rod {rods[0]:g} m" if len(rods) == 1 else \
                    f"each of the rods {', '.join(f'{r:g}' for r in rods)} m (along the last joint axis)"
                raise InputError(f"found no point that {robot.name}'s tip reaches with {with_rods}; give one",
                                 self.point_option)
            points = [found] if self.point_option == "--point" else list(found)
        unknowns = tuple(method_parameter(f"point{g + 1}_{c}", Unit.LENGTH)
                         for g in range(len(points)) for c in "xyz")
        dn = last_d(model)
        known, notes = {}, []
        if rod_known:
            known = {dn.name: model.joints[-1].d}
            notes.append(f"{dn.symbol} (the rod, {model.joints[-1].d:g} m) is known (docs/reference-tables.md).")
        if derived:
            text = "; ".join(f"({', '.join(f'{v:g}' for v in p)})" for p in points)
            many = len(points) > 1
            notes.append(derived_note(f"The touched point{'s' if many else ''} {text} m", robot.name,
                                      self.point_option, plural=many))
        settings = {"points": [list(p) for p in points], "rods": list(rods),
                    "points_from": "derived" if derived else "given", "tip": tip_text(model, rods[0], rod_from)}
        return MethodModel(model, unknowns, np.array(points, dtype=float).reshape(-1), known, (), settings,
                           tuple(notes))

    def row_units(self, exp):
        return (Unit.LENGTH,) * 3

    def validation_model(self, exp):
        return rod_off(exp.model, exp.settings["rods"][0])

    def make_poses(self, exp, count: int, rng: np.random.Generator):
        points, rods = exp.settings["points"], exp.settings["rods"]
        groups = [(g, r) for g in range(len(points)) for r in range(len(rods))]
        Qs, gs, rs = [], [], []
        for (g, r), k in zip(groups, split(count, len(groups))):
            P = np.array(points[g], dtype=float)
            delta = rods[r] - rods[0]
            try:
                Q = solve_ik(exp.model, k, rng, lambda m, P=P: (np.tile(P, (m, 1)), None), rod=delta,
                             what=f"point ({', '.join(f'{v:g}' for v in P)}) m with rod {rods[r]:g} m")
            except InputError:
                raise InputError(self._unreachable(exp, P, rods[r], delta), self.point_option) from None
            Qs.append(Q)
            gs.append(np.full(k, g))
            rs.append(np.full(k, delta))
        return np.concatenate(Qs), np.concatenate(gs), np.concatenate(rs)

    def labels(self, exp, group, rod, at=lambda k: f"row {k + 1}"):
        N = exp.Q.shape[0]
        n_points = len(exp.settings["points"])
        g = np.zeros(N, dtype=int)
        if group is not None:
            gf = np.asarray(group, dtype=float)
            bad = np.flatnonzero((gf != np.round(gf)) | (gf < 0) | (gf > n_points - 1))
            if bad.size:
                raise InputError(f"group {gf[bad[0]]:g} is not a point number 0..{n_points - 1} "
                                 f"({n_points} point{'s' if n_points > 1 else ''})", at(bad[0]))
            g = gf.astype(int)
        empty = sorted(set(range(n_points)) - set(g.tolist()))
        if N and empty:
            raise InputError(f"no pose touches point {empty[0] + 1} (group {empty[0]}): every point given "
                             "must be touched", "group")
        r = np.zeros(N)
        if rod is not None:  # poses files hold absolute rod lengths; the model's d_n has the first
            rods = np.asarray(exp.settings["rods"], dtype=float)
            rv = np.asarray(rod, dtype=float)
            off = np.min(np.abs(rv[:, None] - rods[None, :]), axis=1) > ROD_MATCH
            if off.any():
                k = int(np.flatnonzero(off)[0])
                raise InputError(f"rod {rv[k]:g} m is not one of the rods ({', '.join(f'{v:g}' for v in rods)}) m; "
                                 "give the rods the poses were measured with (--rods)", at(k))
            r = rv - rods[0]
        return g, r

    def _unreachable(self, exp, P, rod: float, delta: float) -> str:
        """How far the point is from the tip's sampled workspace, and a reachable one."""
        tips = workspace(exp.model, delta)
        dist = np.linalg.norm(tips - P, axis=1)
        near, far = np.linalg.norm(tips, axis=1).min(), np.linalg.norm(tips, axis=1).max()
        text = (f"({', '.join(f'{v:g}' for v in P)}) m is out of reach with the rod {rod:g} m: IK from random "
                f"starts within the joint limits found too few poses; it is {dist.min():.3f} m from the nearest "
                f"of {len(tips):,} sampled tip positions (the tip stays {near:.3f} to {far:.3f} m from the base "
                "origin)")
        rods = exp.settings["rods"]
        other = point_for(exp.model, tuple(float(r - rods[0]) for r in rods))
        if other is not None:
            text += f"; try {self.point_option} {','.join(f'{v:g}' for v in other)}"
        return text

    def check_poses(self, exp, source: str, strict: bool = True) -> list[str]:
        tips, _ = tool_pose(exp.model, exp.Q, exp.model.values, exp.rod)
        n_points = len(exp.settings["points"])
        spread = point_spread(tips, exp.group, n_points)
        g = int(np.argmax(spread))
        what = "the tips do not meet at one point" if n_points == 1 else f"the tips on point {g + 1} do not meet"
        return mismatch(exp, source, float(spread[g]), what=what, strict=strict)

    def file_labels(self, exp):
        out = {}
        if "group" in self.pose_columns:
            out["group"] = exp.group
        if "rod" in self.pose_columns:
            out["rod"] = exp.rod + exp.settings["rods"][0]
        return out

    def residual(self, exp, obs, values, unknowns):
        p, _ = tool_pose(exp.model, exp.Q, values, exp.rod)
        return (p - unknowns.reshape(-1, 3)[exp.group]).reshape(-1)

    def tool_rows(self, exp, obs, values, unknowns, Jp, Jr, walk):
        return Jp.reshape(3 * Jp.shape[0], -1)

    def unknown_columns(self, exp, obs, values, unknowns, point):
        N, m = exp.Q.shape[0], unknowns.size
        Jn = np.zeros((N, 3, m))
        for c in range(3):  # d(tip − point)/d point = −I in the pose's own group
            Jn[np.arange(N), c, 3 * exp.group + c] = -1.0
        return Jn.reshape(3 * N, m)


__all__ = ["NOTES_POINT", "PointContact", "ROD_HELP", "last_d", "rod_of", "rod_off", "split", "tip_text", "with_rod"]
