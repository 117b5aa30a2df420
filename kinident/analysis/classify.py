"""Question 1, the incremental table: ○ identifiable, ● weak, ◎ combination, × unidentifiable.

Each free parameter, in table order, is tested against the parameters kept so far (the ○ ones):
one that raises the first-order rank of the scaled, unknown-projected Jacobian is kept (○);
one that does not is excluded as it appears, as the reference tables exclude it, and gets
- no relation when its own column is at rounding level (no first-order effect: × unless a
  higher-order effect makes it ●);
- otherwise a relation naming only kept parameters: its column as a least-squares combination
  of the kept columns (or of one kept parallel column), with the partners whose contribution is
  rounding dropped. The higher-order test (nonlinear.py) then says ◎ (exact) or ● (first order
  only).
Relations that share parameters form one group (a parallel-axis chain is one group: D2 + D3 + D4),
and a relation that scales a set of lengths in proportion to their nominal values is a scale:
of all lengths, or of a subset (relations.py).
Known and computed parameters are not unknowns: they get their own statuses (api.py).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model import Parameter
from . import factor as fac
from . import nonlinear, rank
from .relations import Relation, is_full_scale, make_relation, scale_of
from .status import RelationKind, Status

DROP = 1e-6  # a partner whose contribution |b_j|·‖c_j‖ is below DROP·‖c_k‖ is rounding, not relation


@dataclass(frozen=True, kw_only=True)
class FirstOrder:
    """One row of question 1: a free parameter's status in the incremental table."""

    parameter: Parameter
    status: Status
    rank: int  # rank after this parameter was added (the reference tables' column)
    relation: Relation | None = None
    order: int | None = None  # order of the higher-order effect for ● (2 = ε²)
    group: int | None = None  # the relation group (relations sharing parameters), 1-based

    @property
    def name(self) -> str:
        return self.parameter.name

    @property
    def symbol(self) -> str:
        return self.parameter.symbol


@dataclass(frozen=True, kw_only=True)
class Classification:
    parameters: list[FirstOrder]
    rank: int
    singular_values: np.ndarray
    condition_number: float
    order: list[str]
    R: np.ndarray  # the reduced triangular factor of the free columns (scaled)
    null_vectors: dict = field(default_factory=dict)  # name -> its relation as a null vector (scaled)
    warnings: list[str] = field(default_factory=list)
    factor: fac.Factor | None = None  # the first-order factor it was computed from


def classify(setup, order: list[str] | None = None, F: fac.Factor | None = None, progress=None,
             higher: bool = True) -> Classification:
    """Classify the experiment's free parameters (`setup` is an Experiment), in `order`.
    `F`: the first-order factor (computed here if not given). The finite-move checks are
    question 2 (estimated.py)."""
    F = fac.accumulate(setup, fac.robot_columns(setup), progress) if F is None else F
    params = list(setup.free)
    names = [p.name for p in params]
    order = names if order is None else list(order)
    pos = {nm: k for k, nm in enumerate(names)}
    col_order = [pos[nm] for nm in order]
    R = F.reduced(np.arange(F.p))
    s = rank.singular_values(R)
    smax = float(s[0]) if s.size else 0.0
    tol = rank.RTOL * smax
    ranks, base = rank.incremental_rank(R, col_order, smax)
    status: dict[str, Status] = {}
    relation: dict[str, Relation] = {}
    ho_order: dict[str, int | None] = {}
    kept: list[int] = []
    nulls: dict[str, np.ndarray] = {}
    jobs: list[tuple[str, np.ndarray]] = []
    for k in col_order:
        nm = names[k]
        status[nm] = Status.IDENTIFIABLE
        if k in base:
            kept.append(k)
            continue
        v = np.zeros(len(names))
        v[k] = 1.0
        colnorm = float(np.linalg.norm(R[:, k]))
        if colnorm > tol and kept:
            partners, b = kept_relation(R, k, kept, colnorm)
            if partners:
                v[partners] = -b
                scale = scale_of(setup, F, R, v, list(nulls.values()), tol)
                full = scale is not None and is_full_scale(setup, scale)
                relation[nm] = make_relation(F, params, k, partners, b, scale, full)
                nulls[nm] = v
        jobs.append((nm, v))
    exact = {nm: True for nm, _ in jobs}  # first order only: a dependency is taken as exact
    if higher:
        for (nm, _), ho in zip(jobs, nonlinear.higher_order_all(setup, [v for _, v in jobs], progress)):
            ho_order[nm], exact[nm] = ho.order, ho.exact
    for nm, _ in jobs:
        status[nm] = (Status.COMBINATION if nm in relation else Status.UNIDENTIFIABLE) if exact[nm] else Status.WEAK
    groups = _groups(relation, order)
    rows = [FirstOrder(parameter=params[pos[nm]], status=status[nm], rank=ranks[i], relation=relation.get(nm),
                       order=ho_order.get(nm), group=groups.get(nm)) for i, nm in enumerate(order)]
    n_base = len(base)
    cond = float(smax / s[n_base - 1]) if n_base else float("inf")
    return Classification(parameters=rows, rank=n_base, singular_values=s, condition_number=cond, order=order, R=R,
                          null_vectors=nulls, factor=F)


def kept_relation(R: np.ndarray, k: int, kept: list[int], colnorm: float) -> tuple[list[int], np.ndarray]:
    """Column k as a combination of kept columns: one parallel kept column if there is one
    (D6 against D7 on parallel axes reads better than a spread over the base set), else the
    least-squares combination of all kept columns with the rounding-level partners dropped."""
    twin = duplicate_of(R, k, kept)
    partners = [twin] if twin is not None else list(kept)
    while True:  # drop negligible partners and refit on the rest, until none is negligible
        b, *_ = np.linalg.lstsq(R[:, partners], R[:, k], rcond=None)
        keep = np.abs(b) * np.linalg.norm(R[:, partners], axis=0) > DROP * colnorm
        if keep.all():
            return partners, b
        partners = [j for j, kk in zip(partners, keep) if kk]
        if not partners:
            return [], np.zeros(0)


def duplicate_of(R: np.ndarray, k: int, kept: list[int]) -> int | None:
    """A kept column parallel to column k (|cos| > 1 − 1e-12), if any."""
    ck = R[:, k] / np.linalg.norm(R[:, k])
    for j in kept:
        nj = np.linalg.norm(R[:, j])
        if nj > 0 and abs(ck @ R[:, j]) / nj > 1 - 1e-12:
            return j
    return None


def _groups(relation: dict[str, Relation], order: list[str]) -> dict[str, int]:
    """Relations that share a parameter form one group (union-find over the relation graph);
    groups are numbered in table order of their first member."""
    parent: dict[str, str] = {}

    def find(a):
        while parent.get(a, a) != a:
            a = parent[a]
        return a

    linear = {nm: rel for nm, rel in relation.items() if rel.kind is RelationKind.LINEAR}  # a scale is its own group
    for nm, rel in linear.items():
        for other in rel.partners:
            ra, rb = find(nm), find(other)
            if ra != rb:
                parent[ra] = rb
    partners = {other for rel in linear.values() for other in rel.partners}
    members: dict[str, list[str]] = {}
    for nm in order:
        if nm in relation or nm in partners:
            members.setdefault(find(nm), []).append(nm)
    out = {}
    for gid, (_, names) in enumerate(sorted(members.items(), key=lambda kv: order.index(kv[1][0])), start=1):
        for nm in names:
            out[nm] = gid
    return out


def first_order_statuses(setup, order: list[str] | None = None) -> dict[str, bool]:
    """name -> True (independent of those before it) or False, from the incremental rank
    alone (cheap), adding the parameters in `order` (default table order)."""
    F = fac.accumulate(setup, fac.robot_columns(setup))
    R = F.reduced()
    s = rank.singular_values(R)
    pos = {nm: k for k, nm in enumerate(setup.names)}
    cols = [pos[nm] for nm in (order or setup.names)]
    _, base = rank.incremental_rank(R, cols, float(s[0]) if s.size else 0.0)
    return {nm: k in base for k, nm in enumerate(setup.names)}


__all__ = ["Classification", "FirstOrder", "classify", "duplicate_of", "first_order_statuses",
           "kept_relation"]
