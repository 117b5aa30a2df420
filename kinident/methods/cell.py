"""The cell a robot stands in: joint limits narrower than the robot's own (`--limits`) and a
workspace for the measured tip (`--workspace`: boxes, balls, half-spaces), and drawing poses
inside both.

Limits are given in the robot file's units (angles in its `units.angle`, deg unless it says
rad; a URDF's in rad), or with a unit on either bound (`q1=-170:170deg`, `q3=0:200mm`), and
must lie within the joint's own range where it has one. The workspace constrains the point the
method measures, as `tool_pose` gives it on the method's model (the base or tracker frame).
Poses are drawn by rejection: the method's poses in batches (vectorised), those whose tip
leaves the workspace dropped, until enough remain or MAX_DRAWS_PER_POSE draws per pose wanted
have not found them (an error that names the constraint that rejected most).
"""
from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..io.text import and_more
from ..io import MAX_LENGTH
from ..io.quantities import LENGTHS
from ..kinematics import tool_pose
from ..model import Robot
from .limits import LIMIT_SLACK, beyond_limits, parse_limits, quantity, with_limits

# A tip this close outside a boundary counts as inside: far above the FK's rounding (1e-15
# relative on metre-sized arms) and the IK's 1e-12 m tolerance, far below any real excursion.
TIP_SLACK = 1e-9  # m
MAX_DRAWS_PER_POSE = 100  # rejection gives up below an acceptance of about 1 %
CHUNK = 8192  # tips evaluated per batch: bounds the FK's memory
_TERM = re.compile(r"([+-]?)((?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)?\*?([xyz])")
_OPS = re.compile(r"(<=|>=|≤|≥)")


# -- the workspace ---------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Constraint:
    """One workspace constraint on tip positions p: half-spaces A·p ≤ b (a box is six), or a
    ball |p − center| ≤ radius. `text` is how it was given."""

    text: str
    A: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    b: np.ndarray = field(default_factory=lambda: np.zeros(0))
    center: tuple[float, float, float] | None = None
    radius: float = 0.0

    def outside(self, P: np.ndarray) -> np.ndarray:
        """(N,) True where the tip P (N, 3), in metres, is outside (beyond TIP_SLACK)."""
        out = np.zeros(P.shape[0], dtype=bool)
        if self.A.shape[0]:
            norm = np.linalg.norm(self.A, axis=1)
            out |= np.any((P @ self.A.T - self.b) / norm > TIP_SLACK, axis=1)
        if self.center is not None:
            out |= np.linalg.norm(P - np.asarray(self.center), axis=1) > self.radius + TIP_SLACK
        return out

    def to_dict(self) -> dict:
        d: dict = {"text": self.text}
        if self.A.shape[0]:
            d["halfspaces"] = [[*(float(v) + 0.0 for v in a), float(h) + 0.0] for a, h in zip(self.A, self.b)]
        if self.center is not None:
            d["ball"] = [*self.center, self.radius]
        return d


def parse_workspace(spec) -> tuple[Constraint, ...]:
    """Workspace constraints from `--workspace` texts (one or a list; Constraint instances kept):
    `box:xmin,xmax,ymin,ymax,zmin,zmax`, `ball:cx,cy,cz,r`, or linear inequalities in x, y, z
    (`z>=0.1`, `x+y<=1.2`, `-0.5<=x<=0.5`, `0.5x-y<=300mm`). Lengths in metres, or with a unit
    (mm, cm, m, um); a unit on the last value applies to the values without one."""
    if spec is None:
        return ()
    items = [spec] if isinstance(spec, (str, Constraint)) else list(spec)
    return tuple(item if isinstance(item, Constraint) else _constraint(item) for item in items)


def _constraint(text) -> Constraint:
    if not isinstance(text, str) or not text.strip():
        raise InputError(f"expected a box:, ball: or an inequality such as z>=0.1, got {text!r}", "--workspace")
    text = text.strip()
    where = f"--workspace {text}"
    kind, _, rest = text.partition(":")
    if kind.strip().lower() == "box":
        v = _lengths(rest, 6, where)
        for k, axis in enumerate("xyz"):
            if v[2 * k] >= v[2 * k + 1]:
                raise InputError(f"{axis}min must be below {axis}max (got {v[2 * k]:g} to {v[2 * k + 1]:g} m)", where)
        A = np.vstack([-np.eye(3), np.eye(3)])
        b = np.array([-v[0], -v[2], -v[4], v[1], v[3], v[5]])
        return Constraint(text, A, b)
    if kind.strip().lower() == "ball":
        v = _lengths(rest, 4, where)
        if v[3] <= 0:
            raise InputError(f"the radius must be positive, got {v[3]:g} m", where)
        return Constraint(text, center=(v[0], v[1], v[2]), radius=v[3])
    return _inequality(text, where)


def _lengths(text: str, count: int, where: str) -> list[float]:
    parts = [p.strip() for p in text.split(",")]
    if len(parts) != count:
        raise InputError(f"expected {count} comma-separated lengths, got {len(parts)}", where)
    got = [quantity(p, LENGTHS, where) for p in parts]
    last = next((u for _, u in reversed(got) if u is not None), "m")
    return [_bounded(v * LENGTHS[u or last], where) for v, u in got]


def _inequality(text: str, where: str) -> Constraint:
    parts = _OPS.split(text.replace(" ", ""))
    if len(parts) not in (3, 5):
        raise InputError("expected box:..., ball:... or an inequality such as z>=0.1 or -0.5<=x<=0.5 (<= or >=)",
                         where)
    sides, ops = parts[::2], [{"≤": "<=", "≥": ">="}.get(o, o) for o in parts[1::2]]
    if len(ops) == 2 and ops[0] != ops[1]:
        raise InputError("a double inequality runs one way (a<=x<=b)", where)
    exprs = [_linear(s, where) for s in sides]
    A, b = [], []
    for k, op in enumerate(ops):
        left, right = exprs[k], exprs[k + 1]
        if (left is None) == (right is None):
            raise InputError("each inequality compares a linear expression in x, y, z with a length", where)
        coef, value = (left, _length(sides[k + 1], where)) if left is not None else (right, _length(sides[k], where))
        sign = 1.0 if (op == "<=") == (left is not None) else -1.0  # as n·p ≤ h
        A.append(sign * coef)
        b.append(sign * value)
    return Constraint(text, np.array(A), np.array(b))


def _linear(text: str, where: str) -> np.ndarray | None:
    """The coefficients (x, y, z) of a linear expression, None when the text names no axis."""
    if not any(c in text for c in "xyz"):
        return None
    pos, coef = 0, np.zeros(3)
    for m in _TERM.finditer(text):
        if m.start() != pos or (pos > 0 and not m.group(1)):
            return _bad_expression(text, where)
        axis = "xyz".index(m.group(3))
        if coef[axis] != 0.0:
            return _bad_expression(text, where)
        coef[axis] = (-1.0 if m.group(1) == "-" else 1.0) * (float(m.group(2)) if m.group(2) else 1.0)
        pos = m.end()
    if pos != len(text) or not np.any(coef):
        return _bad_expression(text, where)
    return coef


def _bad_expression(text: str, where: str):
    raise InputError(f"{text!r} is not a linear expression in x, y, z (such as z, x+y, 0.5x-2y), each axis once",
                     where)


def _length(text: str, where: str) -> float:
    v, u = quantity(text, LENGTHS, where)
    return _bounded(v * LENGTHS[u or "m"], where)


def _bounded(v: float, where: str) -> float:
    """A length in m, refused when not finite or beyond MAX_LENGTH (a unit mistake)."""
    if not math.isfinite(v) or abs(v) > MAX_LENGTH:
        raise InputError(f"lengths must be finite and within ±{MAX_LENGTH:g} m", where)
    return v


# -- the cell ----------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Cell:
    """The cell of an experiment: the joint limits given (index -> (lower, upper) SI, narrower
    than the robot's own), the robot's own limits of the method's model joints (`own`, (n, 2)),
    and the workspace constraints."""

    limits: Mapping = field(default_factory=dict)
    workspace: tuple[Constraint, ...] = ()
    own: np.ndarray | None = None

    def __bool__(self) -> bool:
        return bool(self.limits) or bool(self.workspace)

    def given(self) -> dict:
        """The `plan` keywords that give this cell again (SI)."""
        return {"limits": {f"q{i + 1}": tuple(v) for i, v in self.limits.items()} or None,
                "workspace": self.workspace or None}

    def describe(self, robot: Robot) -> str:
        """One line: the limits (degrees or metres) and the workspace."""
        parts = []
        if self.limits:
            parts.append("joint limits " + ", ".join(
                f"q{i + 1} {_range(robot.joints[i].type, lo, hi)}" for i, (lo, hi) in sorted(self.limits.items()))
                + " (--limits)")
        if self.workspace:
            parts.append("tip in " + " and ".join(c.text for c in self.workspace) + " (--workspace)")
        return "; ".join(parts)

    def to_dict(self) -> dict:
        return {"limits": {f"q{i + 1}": [float(lo), float(hi)] for i, (lo, hi) in sorted(self.limits.items())},
                "workspace": [c.to_dict() for c in self.workspace]}


def _range(jtype: str, lo: float, hi: float) -> str:
    if jtype == "R":
        return f"[{math.degrees(lo):g}, {math.degrees(hi):g}]°"
    return f"[{lo:g}, {hi:g}] m"


def tips(exp, Q: np.ndarray, rod: np.ndarray) -> np.ndarray:
    """(N, 3) the measured tips of the method's model at Q (in CHUNK batches)."""
    out = np.empty((Q.shape[0], 3))
    for s in range(0, Q.shape[0], CHUNK):
        out[s:s + CHUNK] = tool_pose(exp.model, Q[s:s + CHUNK], exp.model.values, rod[s:s + CHUNK])[0]
    return out


def outside(exp, Q: np.ndarray, rod: np.ndarray) -> np.ndarray:
    """(N, k) True where pose N leaves the cell: column 0 the --limits, then each constraint."""
    cell = exp.cell
    lim = exp.model.limits
    sensed = np.array([not j.passive for j in exp.model.joints])
    out = np.zeros((Q.shape[0], 1 + len(cell.workspace)), dtype=bool)
    if cell.limits:
        out[:, 0] = (beyond_limits(Q, lim) & sensed).any(axis=1)
    if cell.workspace and Q.shape[0]:
        P = tips(exp, Q, rod)
        for k, c in enumerate(cell.workspace):
            out[:, 1 + k] = c.outside(P)
    return out


def check_points(exp) -> None:
    """The points a contact method touches lie inside the workspace (its tips are those points)."""
    for g, p in enumerate(exp.settings.get("points") or []):
        for c in exp.cell.workspace:
            if c.outside(np.asarray([p], dtype=float))[0]:
                which = f"point {g + 1} " if len(exp.settings["points"]) > 1 else "the touched point "
                raise InputError(f"{which}({', '.join(f'{v:g}' for v in p)}) m is outside it: the tip touches it at "
                                 "every pose; give a point inside (--point, --points)", f"--workspace {c.text}")


def draw_inside(exp, count: int, draw) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`count` poses whose tips satisfy every workspace constraint: batches of `draw(k)` (the
    method's (Q, group, rod)), the first `count` inside kept in the order drawn (so the same
    seed gives the same poses). Refused when MAX_DRAWS_PER_POSE·count draws cannot give them."""
    check_points(exp)
    budget = MAX_DRAWS_PER_POSE * count
    kept, rejected = [], np.zeros(len(exp.cell.workspace), dtype=np.int64)
    inside = drawn = 0
    batch = count
    while inside < count:
        Q, g, r = draw(batch)
        drawn += batch
        out = outside(exp, Q, r)[:, 1:]
        rejected += out.sum(axis=0)
        ok = ~out.any(axis=1)
        kept.append((Q[ok], g[ok], r[ok]))
        inside += int(ok.sum())
        if inside >= count:
            break
        rate_high = (inside + 3) / drawn  # optimistic: 3 more than seen (0 of n: the "rule of three")
        if drawn >= budget or inside + rate_high * (budget - drawn) < count:
            worst = int(np.argmax(rejected))
            raise InputError(f"only {inside:,} of {drawn:,} drawn poses put the tip inside the workspace "
                             f"({count:,} wanted); {exp.cell.workspace[worst].text} rejected most "
                             f"({int(rejected[worst]):,}): widen it or the --limits", "--workspace")
        rate = max(inside / drawn, rate_high / 4)
        batch = int(min(budget - drawn, max(64, math.ceil(1.2 * (count - inside) / rate))))
    Q, g, r = (np.concatenate([k[i] for k in kept])[:count] for i in range(3))
    return Q, g, r


def cell_of(robot: Robot, model: Robot, limits: dict, workspace) -> Cell:
    """The Cell of a method's model (`model`, built on `with_limits(robot, limits)`)."""
    own = model.limits
    for i in limits:
        own[i] = robot.limits[i]
    return Cell(limits=dict(limits), workspace=parse_workspace(workspace), own=own)


def cell_warning(exp, source: str, at) -> str | None:
    """A warning naming the given poses (`at(k)`: "row 5" of a file, "poses[4]") that leave the cell."""
    if not exp.cell or exp.n_poses == 0:
        return None
    bad = np.flatnonzero(outside(exp, exp.Q, exp.rod).any(axis=1))
    if not bad.size:
        return None
    return (f"{source}: {bad.size:,} of {exp.n_poses:,} poses leave the cell ({exp.cell.describe(exp.robot)}): "
            f"{listing(bad, at)}; used as given")


def listing(ks, at, shown: int = 8) -> str:
    """"row 3, row 4 and 12 more": the first `shown` of `ks`, named by `at`."""
    return and_more([at(int(k)) for k in ks[:shown]], len(ks))


def drop_outside(cands, where: str) -> tuple:
    """(the candidates inside the cell, their numbers among those given or None, a note): the
    candidates outside it are dropped (a candidate is a pose one may choose, not a measurement;
    filtering a given set by the cell is what the cell is for). None left is an error."""
    if not cands.cell or cands.n_poses == 0:
        return cands, None, None
    out = outside(cands, cands.Q, cands.rod)
    bad = out.any(axis=1)
    if not bad.any():
        return cands, None, None
    keep = np.flatnonzero(~bad)
    rows = np.flatnonzero(bad)
    row = (lambda k: f"row {k + 2}") if where != "candidates" else (lambda k: f"candidate {k}")
    why = [name for name, n in zip(["--limits", *(c.text for c in cands.cell.workspace)], out.sum(axis=0)) if n]
    if keep.size == 0:
        raise InputError(f"none of the {cands.n_poses:,} candidates is inside the cell (rejected by {', '.join(why)}); "
                         "widen --limits or --workspace, or give other candidates", where)
    note = (f"{rows.size:,} of the {cands.n_poses:,} candidates leave the cell (rejected by {', '.join(why)}) and were "
            f"left out: "
            f"{listing(rows, row)}.")
    return cands.subset(keep), keep, note


__all__ = ["CHUNK", "Cell", "Constraint", "LIMIT_SLACK", "MAX_DRAWS_PER_POSE", "TIP_SLACK", "cell_of", "cell_warning",
           "check_points", "draw_inside", "drop_outside", "outside", "parse_limits", "parse_workspace", "tips",
           "with_limits"]
