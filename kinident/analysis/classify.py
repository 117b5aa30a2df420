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
from .status import Cause, Status

DROP = 1e-6  # a partner whose contribution |b_j|·‖c_j‖ is below DROP·‖c_k‖ is rounding, not relation


@dataclass
class ParameterStatus:
    parameter: Parameter
    status: Status
    rank: int  # rank after this parameter was added (the reference tables' column)
    relation: Relation | None = None
    cause: Cause | None = None
    note: str = ""
    order: int | None = None  # order of the higher-order effect for ● (2 = ε²)
    group: int | None = None  # the relation group (relations sharing parameters), 1-based
    estimated: bool = False  # in the estimated set (question 2)
    finite_moves: str | None = None  # "identified" | "absorbed" | "undecided" | None (not tested)
    absorbed_by: tuple = ()  # the parameters (and method unknowns) that moved to absorb it
    finite_check: object = None  # the finite-move Verdict (status, message, iterations)
    rounding_note: str = ""  # a structure that holds only within the rounding of nominal values
    known_value: float | None = None  # SI, for a known parameter
    if_free: "ParameterStatus | None" = None  # for a known parameter: its status were it unknown

    @property
    def name(self) -> str:
        return self.parameter.name

    @property
    def symbol(self) -> str:
        return self.parameter.symbol

    @property
    def mark(self) -> str:
        return self.status.mark

    @property
    def profile_flat(self) -> bool:
        """Kept for the old JSON/CSV field: a finite move of it is absorbed exactly."""
        return self.finite_moves == "absorbed"


@dataclass
class Classification:
    parameters: list[ParameterStatus]
    rank: int
    singular_values: np.ndarray
    condition_number: float
    order: list[str]
    R: np.ndarray  # the reduced triangular factor of the free columns (scaled)
    null_vectors: dict = field(default_factory=dict)  # name -> its relation as a null vector (scaled)
    warnings: list[str] = field(default_factory=list)
    factor: fac.Factor | None = None  # the first-order factor it was computed from


def classify(setup, order: list[str] | None = None, F: fac.Factor | None = None, progress=None,
             higher: bool = True, profiles: bool = False) -> Classification:
    """Classify the experiment's free parameters (`setup` is an Experiment), in `order`.
    `F`: the first-order factor (computed here if not given). `profiles` is accepted for old
    callers and ignored: the finite-move checks are question 2 (estimated.py)."""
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
    statuses: dict[str, ParameterStatus] = {}
    kept: list[int] = []
    nulls: dict[str, np.ndarray] = {}
    jobs: list[tuple[str, np.ndarray]] = []
    for k_ord, k in enumerate(col_order):
        nm = names[k]
        st = ParameterStatus(params[k], Status.IDENTIFIABLE, ranks[k_ord])
        statuses[nm] = st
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
                st.relation = make_relation(F, params, k, partners, b, scale, full)
                nulls[nm] = v
        jobs.append((nm, v))
    if higher:
        verdicts = nonlinear.higher_order_all(setup, [v for _, v in jobs], progress)
        for (nm, _), ho in zip(jobs, verdicts):
            st = statuses[nm]
            st.order = ho.order
            if ho.exact:
                st.status = Status.COMBINATION if st.relation is not None else Status.UNIDENTIFIABLE
            else:
                st.status = Status.WEAK
    else:  # first order only: a dependency is taken as exact
        for nm, _ in jobs:
            st = statuses[nm]
            st.status = Status.COMBINATION if st.relation is not None else Status.UNIDENTIFIABLE
    _assign_groups(statuses, order)
    n_base = len(base)
    cond = float(smax / s[n_base - 1]) if n_base else float("inf")
    return Classification([statuses[nm] for nm in order], n_base, s, cond, order, R, nulls, factor=F)


def kept_relation(R: np.ndarray, k: int, kept: list[int], colnorm: float) -> tuple[list[int], np.ndarray]:
    """Column k as a combination of kept columns: one parallel kept column if there is one
    (D6 against D7 on parallel axes reads better than a spread over the base set), else the
    least-squares combination of all kept columns with the rounding-level partners dropped."""
    twin = duplicate_of(R, k, kept)
    partners = [twin] if twin is not None else list(kept)
    for _ in range(2):  # drop negligible partners, then refit on the rest
        b, *_ = np.linalg.lstsq(R[:, partners], R[:, k], rcond=None)
        contrib = np.abs(b) * np.linalg.norm(R[:, partners], axis=0)
        keep = contrib > DROP * colnorm
        if keep.all():
            break
        partners = [j for j, kk in zip(partners, keep) if kk]
        if not partners:
            return [], np.zeros(0)
    return partners, b


def duplicate_of(R: np.ndarray, k: int, kept: list[int]) -> int | None:
    """A kept column parallel to column k (|cos| > 1 − 1e-12), if any."""
    ck = R[:, k] / np.linalg.norm(R[:, k])
    for j in kept:
        nj = np.linalg.norm(R[:, j])
        if nj > 0 and abs(ck @ R[:, j]) / nj > 1 - 1e-12:
            return j
    return None


def _assign_groups(statuses: dict, order: list[str]) -> None:
    """Relations that share a parameter form one group (union-find over the relation graph);
    groups are numbered in table order of their first member."""
    parent: dict[str, str] = {}

    def find(a):
        while parent.get(a, a) != a:
            a = parent[a]
        return a

    for nm, st in statuses.items():
        if st.relation is not None and st.relation.kind == "linear":  # a scale is a group of its own
            for other in st.relation.partners:
                ra, rb = find(nm), find(other)
                if ra != rb:
                    parent[ra] = rb
    members: dict[str, list[str]] = {}
    for nm in order:
        st = statuses[nm]
        if st.relation is not None or any(st2.relation is not None and st2.relation.kind == "linear"
                                          and nm in st2.relation.partners for st2 in statuses.values()):
            members.setdefault(find(nm), []).append(nm)
    for gid, (_, names) in enumerate(sorted(members.items(), key=lambda kv: order.index(kv[1][0])), start=1):
        for nm in names:
            statuses[nm].group = gid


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


__all__ = ["Classification", "ParameterStatus", "classify", "duplicate_of", "first_order_statuses",
           "kept_relation"]
