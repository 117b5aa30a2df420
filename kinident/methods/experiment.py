"""The front door: one call builds and validates an experiment — a robot, a measurement method
with its options, the known parameters, the measurement's noise and the prior on the robot's
errors, and the poses — and every algorithm takes it (`analyze(exp)`, `select_poses(exp)`,
`calibrate(exp, data)`), as pinocchio's algorithms take one model. Every option that changes
the model (convention, gains, compliance, fix, the method's rod) is applied here and only here,
so the analysis, the pose selection and the calibration cannot disagree on the model.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from ..errors import InputError
from ..io import load_robot
from ..io.quantities import DEFAULT_PRIOR, Noise, Sizes, noise_sizes, sizes
from ..model import Family, Parameter, Robot, Unit, convert, lookup
from ..model.robot import CONVENTIONS
from .attach import MAX_POSES, attach_poses, check_count, validated
from .base import Method, MethodJacobian
from .cell import Cell, cell_of, draw_inside, parse_limits, parse_workspace, with_limits
from .options import MAX_LENGTH, Options
from .registry import build_options, get_method
from .task import task_configurations

POSE_CHUNK = 8192  # poses made per IK batch: bounds its memory (~30 MB) and lets Ctrl-C and progress in

# The keyword arguments of `experiment` that say how the model is built (`plan`) and which
# attach its poses (`attach_poses`): the convenience forms of the algorithms split on them.
PLAN_KEYS = ("fix", "seed", "convention", "gains", "compliance", "tip", "root", "noise", "prior", "repeatability",
             "task_poses", "limits", "workspace")
POSE_KEYS = ("poses", "poses_file", "group", "rod", "rows_of", "angles", "progress")


@dataclass(frozen=True, eq=False, kw_only=True)
class Experiment:
    """A method applied to a robot at a set of poses: what every later step works on."""

    method: Method
    options: Options
    robot: Robot  # the user's robot (after --convention, --gains and --compliance)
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
    noise: Noise | None = None  # the stated measurement noise (None: estimated from the residual)
    prior: Sizes = field(default_factory=lambda: sizes(DEFAULT_PRIOR, "--errors"))  # the robot's errors
    repeatability: float = 0.0  # m, the RMS of the robot's return error (a floor no model removes)
    task_poses: np.ndarray | None = None  # (V, n) where predicted accuracy is judged (None: random, in the limits)
    task_source: str = ""  # the task poses' file, if any
    source: str = ""  # where the poses came from
    cell: Cell = field(default_factory=Cell)  # --limits (already in the model's joints) and --workspace
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = field(default=())

    # -- what is unknown --------------------------------------------------------------------
    @cached_property
    def free(self) -> tuple[Parameter, ...]:
        """The robot parameters the analysis and calibration treat as unknown: the model's
        active parameters that are neither known nor computed, in table order."""
        return tuple(p for p in self.model.active_parameters if p.name not in self.known and p.name not in self.computed)

    @cached_property
    def memo(self) -> dict:
        """Results the later layers keep with this experiment, by their own keys (calibrate's
        decisions, by the data's poses). Not copied by `replace`: an experiment at other poses
        or settings starts empty."""
        return {}

    def __getstate__(self) -> dict:  # a pickled experiment (a Monte Carlo worker's) starts with an empty memo
        return {k: v for k, v in self.__dict__.items() if k != "memo"}

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.free)

    @property
    def n_poses(self) -> int:
        return self.Q.shape[0]

    @property
    def tip(self) -> str:
        """Where the measured point, or the contact tip, is (one line)."""
        return self.method.tip(self)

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
        return validated(self, Q, group, rod, source, lambda k: f"{source}[{k}]", strict=False)

    def make_poses(self, count: int, rng: np.random.Generator, progress=None) -> "Experiment":
        """The experiment at `count` valid random poses, made by the method in batches of
        POSE_CHUNK (the same poses as one batch when count <= POSE_CHUNK), within the model's
        joint limits (--limits included) and, with a --workspace, with their tips inside it
        (rejection sampling, cell.py)."""
        if self.cell.workspace and count:
            Q, g, r = draw_inside(self, count, lambda k: self._draw(k, rng, progress))
        else:
            Q, g, r = self._draw(count, rng, progress)
        return replace(self, Q=Q, group=g, rod=r)

    def _draw(self, count: int, rng: np.random.Generator, progress=None):
        parts = []
        for start in range(0, count, POSE_CHUNK):
            k = min(POSE_CHUNK, count - start)
            if progress and count > POSE_CHUNK:
                progress(f"making poses: {start:,} of {count:,}")
            parts.append(self.method.make_poses(self, k, rng))
        if not parts:
            return np.zeros((0, self.model.n)), np.zeros(0, dtype=int), np.zeros(0)
        return tuple(np.concatenate([p[i] for p in parts]) for i in range(3))

    def with_random_poses(self, count: int, progress=None, seed: int | None = None) -> "Experiment":
        """The experiment at `count` valid random poses drawn from `seed` (default its own)."""
        seed = self.seed if seed is None else check_seed(seed)
        rng = np.random.default_rng(seed)
        within = f" within the cell ({self.cell.describe(self.robot)})" if self.cell else ""
        return replace(self.make_poses(count, rng, progress), source=f"{count} random valid poses (seed {seed}){within}")

    @property
    def setup(self) -> dict:
        """The `plan` arguments that rebuild this experiment's model on `self.robot` (whose
        convention, gains and compliance are already applied)."""
        return dict(fix=self.fixed or None, seed=self.seed, noise=self.noise, prior=self.prior,
                    repeatability=self.repeatability, task_poses=self.task_poses, **self.cell.given())

    def prior_sd(self, names) -> np.ndarray:
        """(p,) the tolerance prior's sd (SI) of model parameters `names`: the prior's size for
        their unit kind; inf (flat) for the measurement setup's parameters (a tracker frame, a
        marker, a door's hinge: `Method.environment`) and for kinds the prior gives no size."""
        env = self.method.environment(self)
        out = np.full(len(names), np.inf)
        for k, nm in enumerate(names):
            e = self.prior.of(self.model.parameter(nm).unit)
            if nm not in env and e:
                out[k] = e
        return out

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
        new = plan(self.robot, self.method, options, **self.setup)
        remap = np.full(len(pts), -1)
        remap[used] = np.arange(len(used))
        return (replace(new, Q=self.Q, group=remap[self.group], rod=self.rod, source=self.source,
                        warnings=self.warnings, task_source=self.task_source), [g + 1 for g in range(len(pts)) if g not in used])

    def file_columns(self) -> dict[str, np.ndarray]:
        """The poses as a poses file holds them: q1..qn of the sensed joints, plus group/rod."""
        cols = {f"q{i + 1}": self.Q[:, i] for i, j in enumerate(self.model.joints) if not j.passive}
        cols.update(self.method.file_labels(self))
        return cols

    def angle_columns(self) -> list[str]:
        """The joint columns of `file_columns` that are angles (revolute joints)."""
        return [f"q{i + 1}" for i, j in enumerate(self.model.joints) if j.type == "R" and not j.passive]


def plan(robot, method=None, options=None, *, fix=None, seed: int = 0, convention: str | None = None,
         gains: bool = False, compliance: bool = False, tip: str | None = None, root: str | None = None,
         noise=None, prior=None, repeatability=None, task_poses=None, limits=None, workspace=None) -> Experiment:
    """The experiment before its poses (N = 0): robot, method, options, known parameters, the
    model, the unknowns and the settings, all validated. `experiment` adds the poses."""
    robot = prepare_robot(robot, convention, gains, compliance, tip, root)
    m = get_method(default_method(robot) if method is None else method)
    if robot.closed and m.name != "closed-loop":
        raise InputError(f"{robot.name} is a closed loop (loop: closed): only --method closed-loop applies to it",
                         "--method")
    opts = build_options(m, options)
    seed = check_seed(seed)
    lim = parse_limits(limits, robot)
    workspace = parse_workspace(workspace)
    mm = m.model(with_limits(robot, lim), opts)  # derived settings (a point, a plane) within the limits
    fixed = parse_fix(fix, mm.robot, mm.computed)
    notes = list(mm.notes)
    for name, value in fixed.items():
        p, old = mm.robot.parameter(name), mm.robot.nominal()[name]
        if value != old:
            notes.append(f"--fix changes the nominal {p.symbol} from {_si(old, p)} to {_si(value, p)}.")
    model = mm.robot.with_values(fixed) if fixed else mm.robot
    return Experiment(method=m, options=opts, robot=robot, model=model, unknowns=mm.unknowns,
                      unknown_values=np.asarray(mm.unknown_values, dtype=float), known={**mm.known, **fixed},
                      fixed=fixed, computed=tuple(mm.computed), settings=dict(mm.settings),
                      Q=np.zeros((0, model.n)), group=np.zeros(0, dtype=int), rod=np.zeros(0), seed=seed,
                      noise=None if noise is None else noise_sizes(noise, model.reach),
                      prior=sizes(DEFAULT_PRIOR if prior is None else prior, "--errors"),
                      repeatability=_repeatability(repeatability, robot), notes=tuple(notes),
                      cell=cell_of(robot, model, lim, workspace), **task_configurations(task_poses, model))


def experiment(robot, method=None, options=None, *, fix=None, poses=None, group=None, rod=None,
               poses_file=None, seed: int = 0, convention: str | None = None, gains: bool = False,
               compliance: bool = False, tip: str | None = None, root: str | None = None, noise=None,
               prior=None, repeatability=None, task_poses=None, limits=None, workspace=None, angles: str = "rad",
               rows_of: str | None = None, progress=None) -> Experiment:
    """Build and validate an experiment.

    `robot`: a `Robot`, a built-in name, a YAML path, or a URDF path with the chain from `root` to
    `tip` (see `kinident.io.load_urdf`). `method`: a method name (default "pose", or
    "closed-loop" for a `loop: closed` robot). `options`: the method's options, a mapping (text
    or numbers) or its Options instance. `fix`: known parameters, a mapping {name or symbol: SI
    value} or "NAME=VALUE" strings. `convention`: convert the robot first; `gains`, `compliance`:
    switch on the joint gains and the joint compliance under gravity. `noise`: the measurement
    noise ("20um" or "20um,0.01deg"; None: estimated from the residual where needed). `prior`:
    how far the real robot may be from nominal ("1mm,0.1deg", the default). `repeatability`: the
    RMS of the robot's return error ("0.1mm"; default the robot file's `defaults: repeatability`,
    else 0), a floor of the predicted accuracy. `limits`: joint limits of the cell, narrower than
    the robot's own: {joint (q1..qn or its name): (lower, upper) in SI} or the command line's text
    ("q1=-170:170,elbow_joint=-90:45", in the robot file's units unless a bound says deg, rad, mm
    or m). `workspace`: constraints on the measured tip ("box:xmin,xmax,ymin,ymax,zmin,zmax",
    "ball:cx,cy,cz,r", "z>=0.1", "x+y<=1.2"; metres unless a unit is given), one or a list.
    Random poses are drawn inside both; given poses that leave them are used, with a warning.
    `task_poses`: the configurations where the predicted accuracy is judged, an (V, n) array or
    a poses file (default: random within the limits).
    `poses`: a count of random valid poses (default: the method's) or an (N, n) array with
    optional `group`/`rod`; or `poses_file` (joint columns in `angles`, rad or deg, unless
    named q1_deg or q1_rad). Poses given are checked against the method (`Method.check_poses`): a gross
    mismatch in a poses file is an error naming the file; anything less, or in an array, a
    warning. `progress`: a callable taking a short message, called while the poses are made or
    read. `rows_of`: the file an array of poses was read from, so that errors name its rows.
    """
    exp = plan(robot, method, options, fix=fix, seed=seed, convention=convention, gains=gains,
               compliance=compliance, tip=tip, root=root, noise=noise, prior=prior, repeatability=repeatability,
               task_poses=task_poses, limits=limits, workspace=workspace)
    return attach_poses(exp, poses, poses_file=poses_file, group=group, rod=rod, rows_of=rows_of, angles=angles,
                        progress=progress)


def split_setup(setup: dict) -> tuple[dict, dict]:
    """(plan keywords, pose keywords) of the `experiment` keywords a convenience form was given;
    anything else is an error naming it (a typo must not be dropped)."""
    unknown = sorted(set(setup) - set(PLAN_KEYS) - set(POSE_KEYS))
    if unknown:
        raise TypeError(f"unexpected keyword argument(s): {', '.join(unknown)}")
    return ({k: v for k, v in setup.items() if k in PLAN_KEYS}, {k: v for k, v in setup.items() if k in POSE_KEYS})


def as_experiment(exp, method, options, setup: dict, **pose_defaults) -> Experiment:
    """The convenience forms' front door: `exp` itself when it is an Experiment (then nothing
    else may be given: it already holds the robot, method, options, poses and known values),
    else `experiment(exp, method, options, **setup)` with `pose_defaults` for the poses."""
    if isinstance(exp, Experiment):
        given = sorted(k for k, v in {"method": method, "options": options, **setup}.items()
                       if v is not None and k != "progress")
        if given:
            raise InputError(f"{', '.join(given)}: given with an Experiment, which already holds them", "experiment")
        return exp
    plan_kw, pose_kw = split_setup(setup)
    for k, v in pose_defaults.items():
        if pose_kw.get(k) is None and pose_kw.get("poses_file") is None:
            pose_kw[k] = v
    return attach_poses(plan(exp, method, options, **plan_kw), **pose_kw)


def _repeatability(value, robot: Robot) -> float:
    """The repeatability in m: given ("0.1mm" or metres), else the robot file's, else 0."""
    if value is None:
        return float(robot.defaults.get("repeatability", 0.0))
    if isinstance(value, (int, float, np.floating)) and not isinstance(value, bool):
        v = float(value)
        if not np.isfinite(v) or v < 0 or v > MAX_LENGTH:
            raise InputError(f"must be a length between 0 and {MAX_LENGTH:g} m, got {value!r}", "--repeatability")
        return v
    s = sizes(value, "--repeatability", need_length=True)
    return float(s.length)


def default_method(robot: Robot) -> str:
    """The method when none is given: the closed loop for a `loop: closed` robot, else pose."""
    return "closed-loop" if robot.closed else "pose"


def prepare_robot(robot, convention: str | None = None, gains: bool = False, compliance: bool = False,
                  tip: str | None = None, root: str | None = None) -> Robot:
    """A robot by name, path (YAML, or URDF from `root` to `tip`) or `Robot`, converted to
    `convention`, with gains and compliance switched on."""
    if isinstance(robot, Robot) and (tip is not None or root is not None):
        raise InputError("--tip and --root choose the chain of a URDF file, not of a Robot", "--tip")
    robot = robot if isinstance(robot, Robot) else load_robot(robot, tip, root)
    if convention is not None:
        if convention not in CONVENTIONS:
            raise InputError(f"unknown convention {convention!r} (use {', '.join(CONVENTIONS)})", "--convention")
        robot = convert(robot, convention)
    if gains:
        robot = robot.with_families(Family.GAIN)
    if compliance:
        robot = robot.with_families(Family.COMPLIANCE)
    return robot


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


def check_seed(seed) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise InputError(f"must be a whole number, got {seed!r}", "--seed")
    if not 0 <= int(seed) < 2 ** 63:
        raise InputError(f"must be between 0 and 2^63 − 1, got {seed}", "--seed")
    return int(seed)


__all__ = ["Experiment", "MAX_POSES", "PLAN_KEYS", "POSE_KEYS", "as_experiment", "check_count", "check_seed",
           "default_method", "experiment", "parse_fix", "plan", "prepare_robot", "split_setup"]
