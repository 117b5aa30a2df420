"""Classification of every parameter: ○ identifiable, ● weak, ◎ combination, × unidentifiable
— from the scaled Jacobian's incremental rank, the null-space relations and the higher-order
test (nonlinear.py); then the profile checks (nonlinear.py) and the causes (causes.py).
Known and computed parameters are not unknowns: they get their own statuses (api.py).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model import Parameter
from . import nonlinear, rank
from .relations import Relation, make_relation, significant
from .status import Cause, Status


@dataclass
class ParameterStatus:
    parameter: Parameter
    status: Status
    rank: int  # rank after this parameter was added (the reference tables' column)
    relation: Relation | None = None
    cause: Cause | None = None
    profile_flat: bool = False
    note: str = ""
    profile_ratio: float | None = None
    profile_converged: bool = True  # False: the profile refit stopped at its iteration limit
    moved: tuple = ()
    order: int | None = None  # order of the higher-order effect for ● (2 = ε²)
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


@dataclass
class Classification:
    parameters: list[ParameterStatus]
    rank: int
    singular_values: np.ndarray
    condition_number: float
    order: list[str]
    warnings: list[str] = field(default_factory=list)


def classify(setup, order: list[str] | None = None, profiles: bool = True, obs=None) -> Classification:
    """Classify the experiment's free parameters (`setup` is an Experiment), in `order`."""
    obs = setup.simulate() if obs is None else obs
    params = list(setup.free)
    names = [p.name for p in params]
    order = names if order is None else list(order)
    pos = {nm: k for k, nm in enumerate(names)}
    col_order = [pos[nm] for nm in order]
    S = rank.scale_and_reduce(setup, obs)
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
        st = ParameterStatus(params[k], Status.IDENTIFIABLE, ranks[k_ord])
        if k in base:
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
                st.relation = make_relation(S, params, k, partners, b, is_scale)
                relations.append(v)
            ho = nonlinear.higher_order(setup, obs, S, v)
            st.order = ho.order
            if ho.exact:
                st.status = Status.COMBINATION if st.relation is not None else Status.UNIDENTIFIABLE
            else:
                st.status = Status.WEAK
        statuses[nm] = st
    params = [statuses[nm] for nm in order]
    n_base = len(base)
    cond = float(smax / s[n_base - 1]) if n_base else float("inf")
    result = Classification(params, n_base, s, cond, order)
    if profiles:
        run_profiles(setup, obs, result)
    return result


def scale_direction(setup, S, R, smax: float) -> np.ndarray | None:
    """The scaling of every length in proportion to its nominal value (scaled coordinates),
    if it leaves the measurements unchanged (‖J·s‖ ≤ RTOL·σ_max·‖s‖), else None."""
    robot = setup.model
    nominal = robot.values
    s = np.array([nominal[robot.index(p.name)] / S.col_scale[k] if p.is_length else 0.0
                  for k, p in enumerate(setup.free)])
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


def first_order_statuses(setup, order: list[str] | None = None) -> dict[str, bool]:
    """name -> True (independent of those before it) or False, from the incremental rank
    alone (cheap), adding the parameters in `order` (default table order) as the full
    analysis does."""
    S = rank.scale_and_reduce(setup)
    R = rank.triangular_factor(S.J)
    s = rank.singular_values(R)
    pos = {nm: k for k, nm in enumerate(setup.names)}
    cols = [pos[nm] for nm in (order or setup.names)]
    _, base = rank.incremental_rank(R, cols, float(s[0]) if s.size else 0.0)
    return {nm: k in base for k, nm in enumerate(setup.names)}


def run_profiles(setup, obs, result: Classification) -> None:
    """Profile check for every ○ and ● parameter."""
    free_all = [p.name for p in result.parameters if p.status in (Status.IDENTIFIABLE, Status.WEAK)]
    symbols = {p.name: p.symbol for p in setup.free}
    flat = []
    for p in result.parameters:
        if p.name not in free_all:
            continue
        pr = nonlinear.profile(setup, obs, p.name, [nm for nm in free_all if nm != p.name])
        p.profile_flat, p.profile_ratio, p.moved = pr.flat, pr.ratio, pr.moved
        p.profile_converged = pr.converged
        if pr.flat:
            flat.append(p)
    stopped = [p.symbol for p in result.parameters if not p.profile_converged]
    if stopped:
        result.warnings.append(f"the profile refits of {', '.join(stopped)} stopped at their iteration limit "
                               f"({nonlinear.MAX_ITER}): their flat/not-flat verdict is provisional")
    if flat:
        movers = sorted({m for p in flat for m, _ in p.moved[:3]})
        result.warnings.append(
            "profile flat for " + ", ".join(p.symbol for p in flat)
            + ": a finite change of each is absorbed exactly by the others (moving most: "
            + ", ".join(symbols.get(m, m) for m in movers) + "), although the first-order rank counts them.")
