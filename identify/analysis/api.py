"""`identify.analyze`: the analysis pipeline as one call, mirroring `identify analyze`."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..methods import Setup, get_method
from ..robot import Robot
from .causes import assign_causes, reference_statuses
from .classify import ParameterStatus, classify
from .rank import RTOL

REFERENCE_POSES = 200  # well-spread poses used to tell "excitation" from structural causes


@dataclass
class Analysis:
    """The result of an identifiability analysis (fields as in the JSON report)."""

    robot: str
    method: str
    poses: int
    rank: int
    condition_number: float
    singular_values: np.ndarray
    parameters: list[ParameterStatus]
    warnings: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    rank_tolerance: float = RTOL
    setup: Setup | None = field(default=None, repr=False)

    @property
    def table(self):
        """The parameter table as a pandas DataFrame (pandas is imported only here)."""
        import pandas as pd

        return pd.DataFrame([{"name": p.name, "symbol": p.symbol, "status": p.status, "mark": p.mark,
                              "rank": p.rank, "relation": p.relation.text if p.relation else None,
                              "cause": p.cause, "profile_flat": p.profile_flat, "note": p.note}
                             for p in self.parameters])

    def status(self, name: str) -> str:
        return next(p.status for p in self.parameters if p.name == name)

    def to_dict(self) -> dict:
        """Exactly the documented JSON schema."""
        return {"robot": self.robot, "method": self.method, "poses": self.poses, "rank": self.rank,
                "condition_number": _finite(self.condition_number),
                "singular_values": [float(v) for v in self.singular_values],
                "parameters": [{"name": p.name, "symbol": p.symbol, "status": p.status, "mark": p.mark,
                                "rank": p.rank, "relation": p.relation.text if p.relation else None,
                                "cause": p.cause, "profile_flat": bool(p.profile_flat)} for p in self.parameters]}


def _finite(x: float):
    return float(x) if np.isfinite(x) else None


def build_setup(robot, method: str = "pose", poses=None, *, seed: int = 0, options: dict | None = None,
                fix: dict | None = None, group=None, rod=None) -> Setup:
    """Robot (name, path or Robot) + method + poses (count, (N, n) array, or None) -> Setup."""
    from ..robot_file import load_robot

    robot = robot if isinstance(robot, Robot) else load_robot(robot)
    m = get_method(method)
    setup = m.prepare(robot, dict(options or {}))
    if fix:
        setup.robot = setup.robot.with_values(fix)
        setup.fixed.update(fix)
    if poses is None or isinstance(poses, (int, np.integer)):
        count = m.default_poses if poses is None else int(poses)
        if count < m.min_poses:
            raise InputError(f"too few poses: {count}; the {m.name} method needs at least {m.min_poses}", "poses")
        return m.make_poses(setup, count, np.random.default_rng(seed))
    Q = np.atleast_2d(np.asarray(poses, dtype=float))
    if Q.shape[1] != setup.robot.n:
        raise InputError(f"expected {setup.robot.n} joint columns, got {Q.shape[1]}", "poses")
    return m.with_poses(setup, Q, group, rod)


def analyze(robot, method: str = "pose", poses=None, *, seed: int = 0, options: dict | None = None,
            fix: dict | None = None, order: list[str] | None = None, profiles: bool = True,
            group=None, rod=None, setup: Setup | None = None) -> Analysis:
    """Which parameters can `method` identify on `robot` with these poses?

    `poses`: a count of random valid poses (default: the method's), or an (N, n) array of joint
    values (SI) with optional `group`/`rod` arrays. `order` changes the incremental order.
    """
    if setup is None:
        setup = build_setup(robot, method, poses, seed=seed, options=options, fix=fix, group=group, rod=rod)
    if setup.n_poses < setup.method.min_poses:
        raise InputError(f"too few poses: {setup.n_poses}; the {setup.method.name} method needs at least "
                         f"{setup.method.min_poses}", "poses")
    if order is not None:
        unknown = [nm for nm in order if nm not in setup.names]
        if unknown or sorted(order) != sorted(setup.names):
            raise InputError(f"must list each parameter once; unknown or missing: "
                             f"{unknown or sorted(set(setup.names) - set(order))}", "--order")
    from ..blas import single_thread_blas

    with single_thread_blas():
        result = classify(setup, order=order, profiles=profiles)
        needs_ref = any(p.status not in ("identifiable", "computed") for p in result.parameters)
        ref = reference_statuses(setup, max(REFERENCE_POSES, setup.n_poses), result.order) if needs_ref else None
    assign_causes(setup, result, ref)
    warnings = list(result.warnings)
    if any(p.profile_flat for p in result.parameters) and any(p.relation and p.relation.kind == "scale"
                                                              for p in result.parameters):
        warnings.append("the fixed length pins the scale only at first order; two rods of known, different "
                        "lengths (--method multi-rod) fix it for finite moves too")
    return Analysis(robot=setup.robot.name, method=setup.method.name, poses=setup.n_poses, rank=result.rank,
                    condition_number=result.condition_number, singular_values=result.singular_values,
                    parameters=result.parameters, warnings=warnings, notes=list(setup.notes), setup=setup)
