"""`identify.analyze`: the analysis pipeline as one call, mirroring `identify analyze`."""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..blas import single_thread_blas
from ..errors import InputError
from ..methods import Experiment, experiment, only_experiment
from ..model import lookup
from .causes import assign_causes, reference_poses, reference_statuses
from .classify import ParameterStatus, classify
from .rank import RTOL
from .status import Status
from .sweep import RankSweep, parse_counts, rank_sweep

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
    experiment: Experiment | None = field(default=None, repr=False)
    sweep: RankSweep | None = field(default=None, repr=False)  # rank against the number of poses

    @property
    def table(self):
        """The parameter table as a pandas DataFrame (pandas is imported only here)."""
        import pandas as pd

        rows = []
        for p in self.parameters:
            row = {**_row(p), "note": p.note}
            if p.status is Status.KNOWN:  # one cell per column: the status it would have
                row["if_free"] = p.if_free.status.value if p.if_free is not None else None
            rows.append(row)
        return pd.DataFrame(rows)

    def status(self, name: str) -> Status:
        return self.parameter(name).status

    def parameter(self, name: str) -> ParameterStatus:
        for p in self.parameters:
            if name in (p.name, p.symbol):
                return p
        raise KeyError(name)

    def to_dict(self) -> dict:
        """Exactly the documented JSON schema."""
        return {"robot": self.robot, "method": self.method, "poses": self.poses, "rank": self.rank,
                "condition_number": _finite(self.condition_number),
                "singular_values": [float(v) for v in self.singular_values],
                "parameters": [_row(p) for p in self.parameters]}


def _row(p: ParameterStatus) -> dict:
    out = {"name": p.name, "symbol": p.symbol, "status": p.status.value, "mark": p.mark, "rank": p.rank,
           "relation": p.relation.text if p.relation else None, "cause": p.cause.value if p.cause else None,
           "profile_flat": bool(p.profile_flat)}
    if p.status is Status.KNOWN:
        out["known_value"] = p.known_value
        out["if_free"] = _row(p.if_free) if p.if_free is not None else None
    return out


def _finite(x: float):
    return float(x) if np.isfinite(x) else None


def analyze(robot, method=None, options=None, *, poses=None, poses_file=None, group=None, rod=None, seed: int = 0,
            fix=None, convention: str | None = None, gains: bool = False, order=None,
            profiles: bool = True, tip: str | None = None, root: str | None = None, sweep=None) -> Analysis:
    """Which parameters can `method` identify on `robot` with these poses?

    `robot` is a robot (name, path or `Robot`) built into an experiment with the other
    arguments (see `identify.experiment`), or an `Experiment` itself. `order` changes the
    incremental order (code names or table symbols, each free parameter once). `sweep`: pose
    counts ('4,8,16' or a sequence) for the rank against the number of poses, at the first k
    poses of the experiment (whose default pose count is then the largest).
    """
    counts = parse_counts(sweep) if sweep is not None else None
    if counts is not None and poses is None and poses_file is None and not isinstance(robot, Experiment):
        poses = counts[-1]
    if isinstance(robot, Experiment):
        only_experiment(method=method, options=options, poses=poses, poses_file=poses_file, group=group, rod=rod,
                         fix=fix, convention=convention, gains=gains or None, seed=seed or None, tip=tip, root=root)
        exp = robot
    else:
        exp = experiment(robot, method, options, fix=fix, poses=poses, poses_file=poses_file, group=group, rod=rod,
                         seed=seed, convention=convention, gains=gains, tip=tip, root=root)
    order = parse_order(order, exp) if order is not None else None
    with single_thread_blas():
        result = classify(exp, order=order, profiles=profiles)
        needs_ref = any(p.status is not Status.IDENTIFIABLE for p in result.parameters) or exp.known
        reference = reference_poses(exp, max(REFERENCE_POSES, exp.n_poses)) if needs_ref else None
        assign_causes(exp, result, reference_statuses(reference, result.order))
        rows = _all_rows(exp, result, reference)
    warnings = list(exp.warnings) + list(result.warnings)
    scale = any(r.relation is not None and r.relation.kind == "scale" for p in rows for r in (p, p.if_free) if r)
    if scale and any(p.profile_flat for p in result.parameters):
        warnings.append("the fixed length pins the scale only at first order; two rods of known, different "
                        "lengths (--method multi-rod) fix it for finite moves too")
    swept = rank_sweep(exp, counts) if counts is not None else None
    notes = list(exp.notes) + ([swept.text()] if swept is not None else [])
    return Analysis(robot=exp.model.name, method=exp.method.name, poses=exp.n_poses, rank=result.rank,
                    condition_number=result.condition_number, singular_values=result.singular_values,
                    parameters=rows, warnings=warnings, notes=notes, experiment=exp, sweep=swept)


def _all_rows(exp: Experiment, result, reference) -> list[ParameterStatus]:
    """The table: the classified free parameters, the known ones (with the status each would
    have were it unknown) and the computed ones, in the incremental order."""
    by_name = {p.name: p for p in result.parameters}
    if_free = {}
    if exp.known:
        freed = replace(exp, known={})
        loose = classify(freed, order=_order_with(freed, result.order), profiles=False)
        ref = reference_statuses(replace(reference, known={}) if reference is not None else None, loose.order)
        assign_causes(freed, loose, ref)
        if_free = {p.name: p for p in loose.parameters if p.name in exp.known}
    rows, rank = [], 0
    for p in exp.model.active_parameters:
        if p.name in by_name:
            continue
        if p.name in exp.known:
            free = if_free.get(p.name)
            note = f"known: {exp.known[p.name]:g} {p.unit.si}".rstrip()
            if free is not None and free.note:
                note += f"; if unknown: {free.note}"
            row = ParameterStatus(p, Status.KNOWN, 0, note=note, known_value=exp.known[p.name], if_free=free)
        else:
            row = ParameterStatus(p, Status.COMPUTED, 0, note="computed from the loop: a passive joint's variable")
        by_name[p.name] = row
    for name in _order_with(exp, result.order, computed=True):
        row = by_name[name]
        if row.status in (Status.KNOWN, Status.COMPUTED):
            row.rank = rank
        rank = row.rank
        rows.append(row)
    return rows


def _order_with(exp: Experiment, order: list[str], computed: bool = False) -> list[str]:
    """`order` (of free parameters) with the model's other active parameters put back at their
    table positions relative to it."""
    names = [p.name for p in exp.model.active_parameters
             if computed or p.name not in exp.computed]
    free = [nm for nm in order if nm in names]
    slots = iter(free)
    return [next(slots) if nm in set(free) else nm for nm in names]


def parse_order(order, exp: Experiment) -> list[str]:
    """'a0,d1,...' or a list (code names or table symbols) -> code names, each free parameter once."""
    items = [t.strip() for t in order.split(",")] if isinstance(order, str) else list(order)
    out = []
    for key in items:
        p = lookup(exp.free, str(key))
        if p is None:
            known = lookup(exp.model.parameters, str(key))
            why = "it is known or computed, not an unknown" if known is not None else "unknown parameter"
            raise InputError(f"{key!r}: {why}", "--order")
        if p.name in out:
            raise InputError(f"{key!r} is listed twice", "--order")
        out.append(p.name)
    missing = [p.symbol for p in exp.free if p.name not in out]
    if missing:
        raise InputError(f"must list every unknown parameter once; missing {', '.join(missing)}", "--order")
    return out


__all__ = ["Analysis", "analyze", "parse_order"]
