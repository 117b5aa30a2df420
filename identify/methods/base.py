"""The common interface of measurement methods.

A method says what it measures (`measures`), which unknowns it adds besides the robot's
(`nuisance`: unknown points, a plane), its residual e(φ, ν) — zero when model and data agree —
and the Jacobian rows of that residual, and how it makes valid poses on the nominal model.
`prepare` turns a robot, poses and options into a `Setup`: everything the analysis, pose
selection and calibration need, with no method-specific code left in them.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..robot import Robot


@dataclass
class Setup:
    """A method applied to a robot and a set of poses."""

    method: "Method"
    robot: Robot  # as the method models it (rod added, loop rows added, families switched on)
    Q: np.ndarray  # (N, n) joint readings
    group: np.ndarray  # (N,) int: which point / plane / rod group each pose belongs to
    rod: np.ndarray  # (N,) float: extra tool length along the last z axis, per pose (0 if none)
    nuisance_names: tuple[str, ...] = ()
    nuisance_values: np.ndarray = field(default_factory=lambda: np.zeros(0))
    nuisance_is_length: tuple[bool, ...] = ()
    fixed: dict = field(default_factory=dict)  # parameter name -> known value (SI)
    computed: tuple[str, ...] = ()  # parameters the method computes (a passive joint's offset)
    target: np.ndarray | None = None  # measured data where the method compares with data
    options: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)  # method facts worth printing in a report

    @property
    def names(self) -> tuple[str, ...]:
        return self.robot.parameter_names

    @property
    def n_poses(self) -> int:
        return self.Q.shape[0]

    def residual(self, values: np.ndarray | None = None, nuisance: np.ndarray | None = None) -> np.ndarray:
        v = self.robot.values if values is None else values
        nu = self.nuisance_values if nuisance is None else nuisance
        return self.method.residual(self, v, nu)

    def jacobians(self, values: np.ndarray | None = None, nuisance: np.ndarray | None = None):
        """(J_robot (M, p) over `names`, J_nuisance (M, m), row_is_length (M,) bool)."""
        v = self.robot.values if values is None else values
        nu = self.nuisance_values if nuisance is None else nuisance
        return self.method.jacobian(self, v, nu)

    def subset(self, rows: np.ndarray) -> "Setup":
        """The same setup on a subset (or reordering) of the poses."""
        from dataclasses import replace

        return replace(self, Q=self.Q[rows], group=self.group[rows], rod=self.rod[rows],
                       target=None if self.target is None else self.target[rows])


class Method:
    """Base class. Subclasses set the class attributes and implement the four methods."""

    name: str = ""
    measures: str = ""  # one line: what is measured
    rows_per_pose: int = 3
    min_poses: int = 1  # below this the equations cannot even be formed meaningfully
    default_poses: int = 32  # the notes' 32 angle sets
    needs_columns: tuple[str, ...] = ()  # extra poses-file columns ("group", "rod")

    def add_options(self, parser) -> None:  # method-specific CLI options
        pass

    def prepare(self, robot: Robot, options: dict) -> Setup:
        """A `Setup` without poses yet (Q empty); `make_poses`/`with_poses` fill them."""
        raise NotImplementedError

    def make_poses(self, setup: Setup, count: int, rng: np.random.Generator) -> Setup:
        """`count` valid random poses on the nominal model (within joint limits)."""
        raise NotImplementedError

    def with_poses(self, setup: Setup, Q: np.ndarray, group=None, rod=None) -> Setup:
        """Attach poses read from a file (group/rod columns where the method needs them)."""
        from dataclasses import replace

        N = Q.shape[0]
        g = np.zeros(N, dtype=int) if group is None else np.asarray(group, dtype=int)
        r = np.zeros(N) if rod is None else np.asarray(rod, dtype=float)
        return replace(setup, Q=Q, group=g, rod=r)

    def file_rod(self, setup: Setup) -> np.ndarray:
        """The `rod` column a poses file holds for these poses (as `with_poses` reads it)."""
        return setup.rod

    def poses_file(self, setup: Setup) -> str:
        """The poses as a poses file (q1..qn, plus the group/rod columns the method reads)."""
        from ..poses.files import poses_csv

        need = self.needs_columns
        return poses_csv(setup.Q, setup.group if "group" in need else None,
                         self.file_rod(setup) if "rod" in need else None)

    def residual(self, setup: Setup, values: np.ndarray, nuisance: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def jacobian(self, setup: Setup, values: np.ndarray, nuisance: np.ndarray):
        raise NotImplementedError


def empty_setup(method: Method, robot: Robot, **kw) -> Setup:
    return Setup(method=method, robot=robot, Q=np.zeros((0, robot.n)), group=np.zeros(0, dtype=int),
                 rod=np.zeros(0), **kw)


def parse_vector(text, option: str, n: int = 3) -> tuple[float, ...]:
    """'0.6,-0.4,0.3' -> floats; an InputError naming the option otherwise."""
    if isinstance(text, (list, tuple)):
        vals = [float(v) for v in text]
    else:
        try:
            vals = [float(v) for v in str(text).split(",")]
        except ValueError:
            raise InputError(f"expected {n} comma-separated numbers, got {text!r}", option) from None
    if len(vals) != n or not all(np.isfinite(vals)):
        raise InputError(f"expected {n} finite comma-separated numbers, got {text!r}", option)
    return tuple(vals)


def tool_pose(robot: Robot, Q: np.ndarray, values: np.ndarray, rod: np.ndarray):
    """Tool points (N, 3) with the per-pose rod extension, and the tool axes; no Jacobian."""
    from ..kinematics import walk

    w = walk(robot, Q, values)
    p = w.origin + rod[:, None] * w.axes[2] if np.any(rod) else w.origin
    return p, w.axes


def tool_points(robot: Robot, Q: np.ndarray, values: np.ndarray, rod: np.ndarray, rotation: bool = False,
                names=None):
    """Tool points with a per-pose rod extension along the tool z axis, and their Jacobian.

    The rod shifts the point by Δ·z; a rotation column w × (p − o) then gains Δ·(w × z), a
    translation column is unchanged. Returns (p (N,3), Jp (N,3,p), Jr (N,3,p)|None, walk), with
    columns `names` (default `robot.parameter_names`).
    """
    from ..jacobian import jacobian_blocks

    p, Jp, Jr, w = jacobian_blocks(robot, Q, values, names, rotation=True)
    if np.any(rod):
        z = w.axes[2]
        p = p + rod[:, None] * z
        Jp = Jp + rod[:, None, None] * np.cross(Jr, z[:, :, None], axis=1)
    return p, Jp, (Jr if rotation else None), w
