"""Classification of every parameter: ○ identifiable, ● weak, ◎ combination, × unidentifiable,
# computed — from the scaled Jacobian's incremental rank, the null-space relations and the
higher-order test (nonlinear.py); then the profile checks and the causes (causes.py).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import nonlinear, rank
from .relations import Relation, make_relation, significant

MARKS = {"identifiable": "○", "weak": "●", "combination": "◎", "unidentifiable": "×", "computed": "#"}


@dataclass
class ParameterStatus:
    name: str
    symbol: str
    status: str
    mark: str
    rank: int  # rank after this parameter was added (the notes' column)
    relation: Relation | None
    cause: str | None
    profile_flat: bool
    note: str = ""
    profile_ratio: float | None = None
    moved: tuple = ()
    order: int | None = None  # order of the higher-order effect for ● (2 = ε²)


@dataclass
class Classification:
    parameters: list[ParameterStatus]
    rank: int
    singular_values: np.ndarray
    condition_number: float
    order: list[str]
    warnings: list[str] = field(default_factory=list)


def classify(setup, order: list[str] | None = None, profiles: bool = True) -> Classification:
    from ..report.symbols import symbol

    names = list(setup.names)
    order = names if order is None else list(order)
    pos = {nm: k for k, nm in enumerate(names)}
    col_order = [pos[nm] for nm in order]
    S = rank.scale_and_reduce(setup)
    R = rank.triangular_factor(S.J)
    s = rank.singular_values(R)
    smax = float(s[0]) if s.size else 0.0
    ranks, base = rank.incremental_rank(R, col_order, smax)
    statuses: dict[str, ParameterStatus] = {}
    base_so_far: list[int] = []
    scale = scale_direction(setup, S, R, smax)
    relations: list[np.ndarray] = []  # earlier dependencies, as null vectors (scaled)
    for k_ord, k in enumerate(col_order):
        nm = names[k]
        st = ParameterStatus(nm, symbol(nm), "identifiable", "○", ranks[k_ord], None, None, False)
        if nm in setup.computed:
            st.status = "computed"
        elif k in base:
            base_so_far.append(k)
        else:
            colnorm = float(np.linalg.norm(R[:, k]))
            v = np.zeros(len(names))
            v[k] = 1.0
            if colnorm > rank.RTOL * smax:
                twin = duplicate_of(R, k, col_order[:k_ord])
                partners = [twin] if twin is not None else base_so_far
                b = rank.relation(R, k, partners)
                keep = significant(b)
                v[np.array(partners, dtype=int)[keep]] = -b[keep]
                is_scale = scale is not None and explained_by(v, relations, scale)
                st.relation = make_relation(S, names, k, partners, b, is_scale)
                relations.append(v)
            ho = nonlinear.higher_order(setup, S, v)
            st.order = ho.order
            if ho.exact:
                st.status = "combination" if st.relation is not None else "unidentifiable"
            else:
                st.status = "weak"
        st.mark = MARKS[st.status]
        statuses[nm] = st
    params = [statuses[nm] for nm in order]
    n_base = len(base)
    cond = float(smax / s[n_base - 1]) if n_base else float("inf")
    result = Classification(params, n_base, s, cond, order)
    if profiles:
        run_profiles(setup, result)
    return result


def scale_direction(setup, S, R, smax: float) -> np.ndarray | None:
    """The scaling of every length in proportion to its nominal value (scaled coordinates),
    if it leaves the measurements unchanged (‖J·s‖ ≤ RTOL·σ_max·‖s‖), else None."""
    robot = setup.robot
    nominal = robot.values[robot.parameter_index]
    s = np.array([nominal[k] / S.col_scale[k] if robot.is_length(nm) else 0.0
                  for k, nm in enumerate(setup.names)])
    norm = np.linalg.norm(s)
    if norm == 0 or np.linalg.norm(R @ s) > rank.RTOL * smax * norm:
        return None
    return s


def _in_span(v: np.ndarray, vectors: list[np.ndarray]) -> bool:
    if not vectors:
        return False
    A = np.stack(vectors, axis=1)
    c, *_ = np.linalg.lstsq(A, v, rcond=None)
    return bool(np.linalg.norm(v - A @ c) <= 1e-8 * np.linalg.norm(v))


def explained_by(v: np.ndarray, earlier: list[np.ndarray], scale: np.ndarray) -> bool:
    """A dependency is the scale if the scale direction is needed to write it in terms of the
    dependencies found before it (D6 against the base set, where D2 stands for D2 + D3)."""
    return _in_span(v, earlier + [scale]) and not _in_span(v, earlier)


def duplicate_of(R: np.ndarray, k: int, earlier: list[int]) -> int | None:
    """An earlier column parallel to column k (|cos| > 1 − 1e-12), if any: a one-to-one
    relation (D6 against D7 on parallel axes) reads better than one spread over the base set."""
    ck = R[:, k] / np.linalg.norm(R[:, k])
    for j in earlier:
        nj = np.linalg.norm(R[:, j])
        if nj > 0 and abs(ck @ R[:, j]) / nj > 1 - 1e-12:
            return j
    return None


def first_order_statuses(setup, order: list[str] | None = None) -> dict[str, str]:
    """name -> 'identifiable' or 'dependent', from the incremental rank alone (cheap), adding
    the parameters in `order` (default table order) as the full analysis does."""
    S = rank.scale_and_reduce(setup)
    R = rank.triangular_factor(S.J)
    s = rank.singular_values(R)
    pos = {nm: k for k, nm in enumerate(setup.names)}
    cols = [pos[nm] for nm in (order or setup.names)]
    _, base = rank.incremental_rank(R, cols, float(s[0]) if s.size else 0.0)
    return {nm: ("identifiable" if k in base else "dependent") for k, nm in enumerate(setup.names)}


def run_profiles(setup, result: Classification) -> None:
    """Profile check for every ○ and ● parameter not fixed by the user or the method."""
    from ..report.symbols import symbol

    free_all = [p.name for p in result.parameters if p.status in ("identifiable", "weak") and p.name not in setup.fixed]
    flat = []
    for p in result.parameters:
        if p.name not in free_all:
            continue
        pr = nonlinear.profile(setup, p.name, [nm for nm in free_all if nm != p.name])
        p.profile_flat, p.profile_ratio, p.moved = pr.flat, pr.ratio, pr.moved
        if pr.flat:
            flat.append(p)
    if flat:
        movers = sorted({m for p in flat for m, _ in p.moved[:3]})
        result.warnings.append(
            "profile flat for " + ", ".join(symbol(p.name) for p in flat)
            + ": a finite change of each is absorbed exactly by the others (moving most: "
            + ", ".join(symbol(m) for m in movers) + "), although the first-order rank counts them.")
