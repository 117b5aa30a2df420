"""`fixed-point`: the tool tip is taught to one unknown point m times (the notes' method).

Only joint readings are used. The unknown point is a nuisance unknown; eliminating it by least
squares is the same as the notes' differences r_1 − r_i = (J_1 − J_i)·Δφ (it projects the rows
onto the complement of a common translation), but it does not single out pose 1.
`multi-point` and `multi-rod` are the same equations with more points or several rods.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from .base import Method, Setup, empty_setup, parse_vector, tool_points, tool_pose

NOTES_POINT = (0.6, -0.4, 0.3)  # the notes' point, metres
NOTES_ROD = 0.1  # the notes' probe rod, d6 = 0.1 m along the last z axis


def with_rod(robot, rod: float):
    """The robot with a probe rod of length `rod` added along its last z axis (to d_n)."""
    last = robot.joints[-1]
    if last.beta is not None or last.type != "R":
        raise InputError("the last joint must be a revolute DH/MDH row to carry a rod along its z axis", "--rod")
    return robot.with_values({f"d{robot.n}": last.d + rod})


class PointContact(Method):
    """Tips touching unknown points. Residual per pose: tip(q, rod) − point[group], 3 rows."""

    measures = "joint readings while the tip touches unknown fixed points"
    rows_per_pose = 3
    default_points: tuple = (NOTES_POINT,)
    default_rods: tuple = (NOTES_ROD,)
    default_poses = 32  # in all; the notes' 32 angle sets

    def add_options(self, parser) -> None:
        pass

    def _build(self, robot, points, rods, fix_rod: bool) -> Setup:
        model = with_rod(robot, rods[0])
        names = tuple(f"point{g + 1}_{c}" for g in range(len(points)) for c in "xyz")
        fixed = {f"d{robot.n}": model.joints[-1].d} if fix_rod else {}
        setup = empty_setup(self, model, nuisance_names=names,
                            nuisance_values=np.array(points, dtype=float).reshape(-1),
                            nuisance_is_length=(True,) * len(names), fixed=fixed,
                            options={"points": [list(p) for p in points], "rods": list(rods)})
        if fix_rod:
            setup.notes.append(f"D{robot.n} (the rod, {model.joints[-1].d:g} m) is known: it is the length "
                               "reference, as in the notes.")
        return setup

    def make_poses(self, setup: Setup, count: int, rng: np.random.Generator) -> Setup:
        from ..poses.ik import solve_ik

        points, rods = setup.options["points"], setup.options["rods"]
        groups = [(g, r) for g in range(len(points)) for r in range(len(rods))] if len(rods) > 1 else \
                 [(g, 0) for g in range(len(points))]
        per = _split(count, len(groups))
        Qs, gs, rs = [], [], []
        for (g, r), k in zip(groups, per):
            P = np.array(points[g], dtype=float)
            delta = rods[r] - rods[0]
            Q = solve_ik(setup.robot, k, rng, lambda m, P=P: (np.tile(P, (m, 1)), None), rod=delta,
                         what=f"point ({', '.join(f'{v:g}' for v in P)}) m with rod {rods[r]:g} m")
            Qs.append(Q)
            gs.append(np.full(k, g))
            rs.append(np.full(k, delta))
        # rs already holds the extension beyond the first rod: attach as the base class does.
        return Method.with_poses(self, setup, np.concatenate(Qs), np.concatenate(gs), np.concatenate(rs))

    def file_rod(self, setup: Setup) -> np.ndarray:
        return setup.rod + setup.options["rods"][0]  # the file holds absolute rod lengths

    def with_poses(self, setup: Setup, Q, group=None, rod=None) -> Setup:
        n_points = len(setup.options["points"])
        g = np.zeros(len(Q), dtype=int) if group is None else np.asarray(group, dtype=int)
        if g.size and (g.min() < 0 or g.max() >= n_points):
            raise InputError(f"group must be 0..{n_points - 1} (one per point)", "group")
        # The poses file gives absolute rod lengths; the model's d_n already holds the first rod.
        r = np.zeros(len(Q)) if rod is None else np.asarray(rod, dtype=float) - setup.options["rods"][0]
        return super().with_poses(setup, Q, g, r)

    def residual(self, setup: Setup, values, nuisance):
        p, _ = tool_pose(setup.robot, setup.Q, values, setup.rod)
        pts = nuisance.reshape(-1, 3)[setup.group]
        return (p - pts).reshape(-1)

    def jacobian(self, setup: Setup, values, nuisance):
        _, Jp, _, _ = tool_points(setup.robot, setup.Q, values, setup.rod)
        N, m = setup.n_poses, len(setup.nuisance_names)
        Jn = np.zeros((N, 3, m))
        for c in range(3):  # d(tip − point)/d point = −I in the pose's own group
            Jn[np.arange(N), c, 3 * setup.group + c] = -1.0
        rows_len = np.ones(3 * N, dtype=bool)
        return Jp.reshape(3 * N, -1), Jn.reshape(3 * N, m), rows_len


def _split(count: int, parts: int) -> list[int]:
    base, extra = divmod(count, parts)
    return [base + (k < extra) for k in range(parts)]


class FixedPoint(PointContact):
    name = "fixed-point"
    min_poses = 2

    def add_options(self, parser) -> None:
        parser.add_argument("--point", help="the touched point x,y,z in metres (default 0.6,-0.4,0.3; "
                            "it is unknown to the calibration and only used to make poses)")
        parser.add_argument("--rod", type=float, help="probe rod length along the last z axis, m (default 0.1)")

    def prepare(self, robot, options: dict) -> Setup:
        point = parse_vector(options["point"], "--point") if options.get("point") else NOTES_POINT
        rod = NOTES_ROD if options.get("rod") is None else float(options["rod"])
        if not np.isfinite(rod) or rod < 0:
            raise InputError("must be a finite length >= 0 (metres)", "--rod")
        return self._build(robot, [point], [rod], fix_rod=True)
