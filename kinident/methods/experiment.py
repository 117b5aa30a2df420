"""The front door: one call builds and validates an experiment — a robot, a measurement method
with its options, the known parameters and the poses — for the analysis, the pose selection
and the calibration alike. The CLI calls it too, so both accept and reject the same things.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from ..errors import InputError
from ..io import load_robot, read_poses
from ..io.bounds import MAX_POSES  # beyond this a count is a typo; the analysis streams, but the poses are held
from ..model import Family, Parameter, Robot, Unit, convert, lookup
from ..model.robot import CONVENTIONS
from .base import Method, MethodJacobian
from .options import MAX_LENGTH, Options
from .registry import build_options, get_method

LIMIT_SLACK = 1e-9  # rad or m: readings this far outside a limit are rounding, not a mistake
POSE_CHUNK = 8192  # poses made per IK batch: bounds its memory (~30 MB) and lets Ctrl-C and progress in


@dataclass(frozen=True, eq=False)
class Experiment:
    """A method applied to a robot at a set of poses: what every later step works on."""

    method: Method
    options: Options
    robot: Robot  # the user's robot (after --convention and --gains)
    model: Robot  # the method's model, with the known values applied
    unknowns: tuple[Parameter, ...]  # the method's own unknowns (points, plane)
    unknown_values: np.ndarray
    known: dict  # name -> SI value: the method's known parameters and the user's --fix
    fixed: dict  # the user's --fix only (name -> SI value)
    computed: tuple[str, ...]
    settings: dict  # the method's resolved settings (point, rods, plane, ...), SI
    Q: np.ndarray  # (N, n) joint readings, SI
    group: np.ndarray  # (N,) which point / plane each pose belongs to
    rod: np.ndarray  # (N,) rod extension beyond the model's d_n, per pose
    seed: int = 0
    source: str = ""  # where the poses came from
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = field(default=())

    # -- what is unknown --------------------------------------------------------------------
    @cached_property
    def free(self) -> tuple[Parameter, ...]:
        """The robot parameters the analysis and calibration treat as unknown: the model's
        active parameters that are neither known nor computed, in table order."""
        return tuple(p for p in self.model.active_parameters if p.name not in self.known and p.name not in self.computed)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.free)

    @property
    def n_poses(self) -> int:
        return self.Q.shape[0]

    @cached_property
    def row_units(self) -> tuple[Unit, ...]:
        return self.method.row_units(self)

    @property
    def rows_per_pose(self) -> int:
        return len(self.row_units)

    # -- the method's equations -------------------------------------------------------------
    def _vals(self, values, unknowns):
        return (self.model.values if values is None else values,
                self.unknown_values if unknowns is None else unknowns)

    def simulate(self, values=None, unknowns=None):
        """The data a robot with these values (default nominal) gives at these poses."""
        v, u = self._vals(values, unknowns)
        return self.method.simulate(self, v, u)

    def residual(self, obs, values=None, unknowns=None) -> np.ndarray:
        v, u = self._vals(values, unknowns)
        return self.method.residual(self, obs, v, u)

    def jacobian(self, obs, values=None, unknowns=None, names=None) -> MethodJacobian:
        v, u = self._vals(values, unknowns)
        return self.method.jacobian(self, obs, v, u, self.names if names is None else tuple(names))

    # -- other poses ------------------------------------------------------------------------
    def subset(self, rows) -> "Experiment":
        """The same experiment on a subset (or reordering) of the poses."""
        rows = np.asarray(rows, dtype=int)
        return replace(self, Q=self.Q[rows], group=self.group[rows], rod=self.rod[rows])

    def with_poses(self, Q, group=None, rod=None, source: str = "poses") -> "Experiment":
        """The same experiment at other poses (validated as the front door validates them; a
        mismatch with the method's constraint is a warning, see `checks.py`)."""
        return _attach(self, Q, group, rod, source, lambda k: f"{source}[{k}]", strict=False)

    def make_poses(self, count: int, rng: np.random.Generator, progress=None) -> "Experiment":
        """The experiment at `count` valid random poses, made by the method in batches of
        POSE_CHUNK (the same poses as one batch when count <= POSE_CHUNK)."""
        parts = []
        for start in range(0, count, POSE_CHUNK):
            k = min(POSE_CHUNK, count - start)
            if progress and count > POSE_CHUNK:
                progress(f"making poses: {start:,} of {count:,}")
            parts.append(self.method.make_poses(self, k, rng))
        if not parts:
            return replace(self, Q=np.zeros((0, self.model.n)), group=np.zeros(0, dtype=int), rod=np.zeros(0))
        Q, g, r = (np.concatenate([p[i] for p in parts]) for i in range(3))
        return replace(self, Q=Q, group=g, rod=r)

    def without_untouched_points(self) -> tuple["Experiment", list[int]]:
        """The experiment without the unknown points that no pose touches (their unknowns leave
        with them; groups renumbered), and the numbers (1-based) of the points dropped. A chosen
        subset of poses may leave a point untouched; the front door refuses such a poses file,
        so the selection hands back the experiment its poses file belongs to."""
        pts = self.settings.get("points") or []
        if len(pts) < 2 or "group" not in self.method.pose_columns:
            return self, []
        used = sorted(set(self.group.tolist()))
        if len(used) == len(pts):
            return self, []
        options = replace(self.options, points=tuple(tuple(pts[g]) for g in used))
        new = plan(self.robot, self.method, options, fix=self.fixed or None, seed=self.seed)
        remap = np.full(len(pts), -1)
        remap[used] = np.arange(len(used))
        return (replace(new, Q=self.Q, group=remap[self.group], rod=self.rod, source=self.source,
                        warnings=self.warnings), [g + 1 for g in range(len(pts)) if g not in used])

    def file_columns(self) -> dict[str, np.ndarray]:
        """The poses as a poses file holds them: q1..qn of the sensed joints, plus group/rod."""
        cols = {f"q{i + 1}": self.Q[:, i] for i, j in enumerate(self.model.joints) if not j.passive}
        cols.update(self.method.file_labels(self))
        return cols


def plan(robot, method=None, options=None, *, fix=None, seed: int = 0, convention: str | None = None,
         gains: bool = False, tip: str | None = None, root: str | None = None) -> Experiment:
    """The experiment before its poses (N = 0): robot, method, options, known parameters, the
    model, the unknowns and the settings, all validated. `experiment` adds the poses."""
    robot = prepare_robot(robot, convention, gains, tip, root)
    if method is None:
        method = "closed-loop" if robot.closed else "pose"
    m = get_method(method)
    if robot.closed and m.name != "closed-loop":
        raise InputError(f"{robot.name} is a closed loop (loop: closed): only --method closed-loop applies to it",
                         "--method")
    opts = build_options(m, options)
    seed = check_seed(seed)
    mm = m.model(robot, opts)
    fixed = parse_fix(fix, mm.robot, mm.computed)
    notes = list(mm.notes)
    for name, value in fixed.items():
        p, old = mm.robot.parameter(name), mm.robot.nominal()[name]
        if value != old:
            notes.append(f"--fix changes the nominal {p.symbol} from {_si(old, p)} to {_si(value, p)}.")
    model = mm.robot.with_values(fixed) if fixed else mm.robot
    known = {**mm.known, **fixed}
    return Experiment(m, opts, robot, model, mm.unknowns, np.asarray(mm.unknown_values, dtype=float), known, fixed,
                      tuple(mm.computed), dict(mm.settings), np.zeros((0, model.n)), np.zeros(0, dtype=int),
                      np.zeros(0), seed, notes=tuple(notes))


def experiment(robot, method=None, options=None, *, fix=None, poses=None, group=None, rod=None,
               poses_file=None, seed: int = 0, convention: str | None = None, gains: bool = False,
               tip: str | None = None, root: str | None = None, rows_of: str | None = None,
               progress=None) -> Experiment:
    """Build and validate an experiment.

    `robot`: a `Robot`, a built-in name, a YAML path, or a URDF path with the chain from `root` to
    `tip` (see `kinident.io.load_urdf`). `method`: a method name (default
    "pose", or "closed-loop" for a `loop: closed` robot). `options`: the method's options, a
    mapping (text or numbers) or its Options instance. `fix`: known parameters, a mapping
    {name or symbol: SI value} or "NAME=VALUE" strings. `poses`: a count of random valid poses
    (default: the method's) or an (N, n) array with optional `group`/`rod`; or `poses_file`.
    Poses given are checked against the method (`Method.check_poses`): a gross mismatch in a
    poses file is an error naming the file; anything less, or in an array, a warning. `progress`: a callable taking a short
    message, called while the poses are made or read. `rows_of`: the file an array of poses was
    read from, so that errors name its rows.
    """
    exp = plan(robot, method, options, fix=fix, seed=seed, convention=convention, gains=gains, tip=tip, root=root)
    if poses_file is not None:
        if poses is not None:
            raise InputError("give either a pose count/array or a poses file, not both", "--poses-file")
        return attach_poses_file(exp, poses_file, progress)
    if poses is None or isinstance(poses, (int, np.integer)) and not isinstance(poses, bool):
        count = exp.method.default_poses if poses is None else int(poses)
        _check_count(exp.method, count, "--poses")
        rng = np.random.default_rng(exp.seed)
        return replace(exp.make_poses(count, rng, progress), source=f"{count} random valid poses (seed {exp.seed})")
    if isinstance(poses, (bool, float, str)):
        raise InputError(f"expected a pose count or an (N, {exp.model.n}) array, got {poses!r}", "--poses")
    if rows_of is not None:
        return attach_file_rows(exp, poses, group, rod, rows_of)
    return exp.with_poses(poses, group, rod, source="poses")


def prepare_robot(robot, convention: str | None = None, gains: bool = False, tip: str | None = None,
                  root: str | None = None) -> Robot:
    """A robot by name, path (YAML, or URDF from `root` to `tip`) or `Robot`, converted to
    `convention`, with gains switched on."""
    if isinstance(robot, Robot) and (tip is not None or root is not None):
        raise InputError("--tip and --root choose the chain of a URDF file, not of a Robot", "--tip")
    robot = robot if isinstance(robot, Robot) else load_robot(robot, tip, root)
    if convention is not None:
        if convention not in CONVENTIONS:
            raise InputError(f"unknown convention {convention!r} (use {', '.join(CONVENTIONS)})", "--convention")
        robot = convert(robot, convention)
    if gains:
        robot = robot.with_families(Family.GAIN)
    return robot


def attach_poses_file(exp: Experiment, path, progress=None) -> Experiment:
    """The experiment at the poses of a poses file (q1..qn, plus the method's group/rod)."""
    path = str(path)
    optional = tuple(i for i, j in enumerate(exp.model.joints) if j.passive)
    Q, cols = read_poses(path, exp.model.n, exp.method.pose_columns, optional, max_rows=MAX_POSES, progress=progress)
    return attach_file_rows(exp, Q, cols.get("group"), cols.get("rod"), path)


def attach_file_rows(exp: Experiment, Q, group, rod, path) -> Experiment:
    """The experiment at poses read from the file `path` (pose k is its row k + 2): validated as
    the front door validates poses, errors naming the row, and poses that grossly miss the
    method's constraint refused (a file's poses are what a user measured: checks.py)."""
    path = str(path)
    return _attach(exp, Q, group, rod, path, lambda k: f"{path}: row {k + 2}", strict=True)


def _attach(exp: Experiment, Q, group, rod, source: str, at, strict: bool) -> Experiment:
    try:
        Q = np.array(Q, dtype=float)
    except (TypeError, ValueError):
        raise InputError("joint values must be numbers", source) from None
    if Q.ndim == 1 and Q.size == exp.model.n:
        Q = Q[None, :]
    if Q.ndim != 2 or Q.shape[1] != exp.model.n:
        raise InputError(f"expected joint values of shape (N, {exp.model.n}), got {Q.shape}", source)
    bad = np.argwhere(~np.isfinite(Q))
    if bad.size:
        raise InputError(f"q{bad[0][1] + 1} is not finite", at(int(bad[0][0])))
    _check_count(exp.method, Q.shape[0], source)
    lim = exp.model.limits
    sensed = np.array([not j.passive for j in exp.model.joints])
    out = ((Q < lim[:, 0] - LIMIT_SLACK) | (Q > lim[:, 1] + LIMIT_SLACK)) & sensed
    if out.any():
        r, c = (int(v) for v in np.argwhere(out)[0])
        raise InputError(f"q{c + 1} = {Q[r, c]:g} is outside the joint limits [{lim[c, 0]:g}, {lim[c, 1]:g}] "
                         "(radians or metres)", at(r))
    for name, col in (("group", group), ("rod", rod)):
        if col is not None and np.shape(col) != (Q.shape[0],):
            raise InputError(f"expected {Q.shape[0]} values, one per pose", f"{source}: {name}")
    staged = replace(exp, Q=Q, group=np.zeros(Q.shape[0], dtype=int), rod=np.zeros(Q.shape[0]))
    g, r = exp.method.labels(staged, group, rod, at)
    attached = replace(staged, group=g, rod=r, source=source)
    found = exp.method.check_poses(attached, source, strict)
    if found:
        attached = replace(attached, warnings=(*attached.warnings, *found))
    return attached


def parse_fix(fix, robot: Robot, computed=()) -> dict[str, float]:
    """Known parameters as {code name: SI value}, from a mapping or "NAME=VALUE" strings
    (code names or table symbols: d6, D6, alpha5, α5)."""
    if fix is None:
        return {}
    items = list(fix.items()) if isinstance(fix, Mapping) else []
    if not isinstance(fix, Mapping):
        for text in ([fix] if isinstance(fix, str) else list(fix)):
            if not isinstance(text, str) or "=" not in text:
                raise InputError("expected NAME=VALUE", f"--fix {text}")
            key, value = (t.strip() for t in text.split("=", 1))
            items.append((key, value))
    out: dict[str, float] = {}
    for key, value in items:
        where = f"--fix {key}={value}"
        p = lookup(robot.parameters, str(key))
        if p is None:
            raise InputError(f"unknown parameter {key!r}", where)
        if p.name in computed:
            raise InputError(f"{p.symbol} is computed by the method, it cannot be known", where)
        if p.name not in robot.parameter_names:
            raise InputError(f"{p.symbol} is not a parameter of this experiment (its family is off)", where)
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise InputError("value must be a number (SI: m, rad)", where) from None
        bound = MAX_LENGTH if p.unit is Unit.LENGTH else 1e3
        if not np.isfinite(v) or abs(v) > bound:
            raise InputError(f"value must be finite and within ±{bound:g} (SI)", where)
        if p.name in out and out[p.name] != v:
            raise InputError(f"{p.symbol} is given twice with different values", where)
        out[p.name] = v
    return out


def _si(value: float, p: Parameter) -> str:
    return f"{value:g} {p.unit.si}".rstrip()


def only_experiment(**given) -> None:
    """An Experiment already fixes the robot, method, options, poses and known parameters:
    the same arguments given beside one are an error, not silently dropped."""
    extra = sorted(k for k, v in given.items() if v is not None)
    if extra:
        raise InputError(f"{', '.join(extra)}: given with an Experiment, which already holds them", "experiment")


def check_seed(seed) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise InputError(f"must be a whole number, got {seed!r}", "--seed")
    if not 0 <= int(seed) < 2 ** 63:
        raise InputError(f"must be between 0 and 2^63 − 1, got {seed}", "--seed")
    return int(seed)


def _check_count(method: Method, count: int, where: str) -> None:
    if count < method.min_poses:
        raise InputError(f"too few poses: {count}; the {method.name} method needs at least {method.min_poses}", where)
    if count > MAX_POSES:
        raise InputError(f"{count} poses is more than the {MAX_POSES:,} this tool takes", where)


__all__ = ["Experiment", "MAX_POSES", "attach_file_rows", "attach_poses_file", "check_seed", "experiment", "only_experiment", "parse_fix",
           "plan", "prepare_robot"]
