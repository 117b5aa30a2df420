"""Nonlinear checks: does a first-order dependency hold exactly, and is a first-order
identifiable parameter still identifiable once finite moves are allowed?

Higher-order test (◎ against ●). Step along the relation v (scaled coordinates) by ε, evaluate
the residual change Δe(ε), remove what first-order changes of the relation's own parameters
(the parameter and its partners) and of the method's unknowns (points, plane) can absorb — the
projection onto their scaled columns — and look at what is left. Other parameters are not
allowed to absorb it: that is what makes ● differ from ◎. In the notes' case, stepping α5 with
D5 shortens the probe by D6·(1 − cos ε); that is a change of scale, which a first-order move of
all the other lengths could absorb, and that is exactly why the profile of the large lengths is
flat (below), not a reason to call α5 exact. The leftover is compared with an absolute floor of FLOOR·√M in scaled units
(FLOOR = 1e-10: 1e-10·L per row, i.e. 0.1 nm on a 1 m robot; rounding of residuals of size ~L
is ~1e-16·L per row, while a genuine second-order term at ε = 1e-2 is ~1e-4·L). Above the floor
the dependency is only first-order (●); the growth of the leftover between ε = 1e-3 and 1e-2
gives its order (2 for ε², 3 for ε³). At the floor for every ε, the dependency is exact (◎), or,
for a parameter with no first-order effect, it has no effect at all (×).

Profile check (flat or not). Fix one parameter at nominal + δ (δ = 1 mm, 1 mrad, or 1e-3 for a
gain), hold the ◎ and × parameters at nominal, and refit the other ○ and ● parameters and the
method's own unknowns by bounded nonlinear least squares from nominal, on simulated perfect
data. The trust region is ±0.1 rad for angles (and gains) and ±5% of the robot's reach for
lengths. Without it a fixed-point refit can collapse the robot onto the point, a trivial global
solution. The profile is flat when the refit brings the residual down to FLAT_RTOL = 1e-5 of its
value before the refit: the data then cannot tell the shifted parameter from nominal. On the
notes' PUMA cases flat profiles end at ≤ 1e-7 and identifiable ones at ≥ 3e-2 (bounded
Levenberg–Marquardt, lsq.py, at most 50 iterations), so the threshold sits well inside the gap.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .lsq import bounded_lm
from .rank import orthonormal_basis

EPS = (1e-3, 1e-2)
FLOOR = 1e-10
FLAT_RTOL = 1e-5
ANGLE_BOUND = 0.1
LENGTH_BOUND = 0.05  # of the robot's reach
DELTA = 1e-3
MAX_ITER = 50  # Levenberg–Marquardt iterations per refit (lsq.py)


@dataclass
class HigherOrder:
    exact: bool
    order: int | None  # 2 for ε², 3 for ε³, ...; None when exact
    leftover: tuple[float, ...]  # per ε, scaled units


def _values_along(setup, names_idx, direction_si: np.ndarray, eps: float) -> np.ndarray:
    v = setup.model.values
    v[names_idx] += eps * direction_si
    return v


def free_index(setup) -> np.ndarray:
    """Positions of the experiment's free parameters in the model's full value vector."""
    return np.array([setup.model.index(p.name) for p in setup.free], dtype=int)


def higher_order(setup, obs, scaled, v_scaled: np.ndarray) -> HigherOrder:
    """Leftover of the residual along the relation `v_scaled` after first-order absorption by
    the relation's own parameters and the method's unknowns."""
    p = len(setup.names)
    involved = np.flatnonzero(v_scaled)
    U = orthonormal_basis(scaled.J_full[:, np.r_[involved, np.arange(p, scaled.J_full.shape[1])]])
    idx = free_index(setup)
    e0 = setup.residual(obs)
    M = e0.size
    left = []
    for eps in EPS:
        de = (setup.residual(obs, _values_along(setup, idx, v_scaled * scaled.col_scale, eps)) - e0) * scaled.row_scale
        left.append(float(np.linalg.norm(de - U @ (U.T @ de))))
    floor = FLOOR * np.sqrt(M)
    if max(left) <= floor:
        return HigherOrder(True, None, tuple(left))
    order = np.log(max(left[1], 1e-300) / max(left[0], 1e-300)) / np.log(EPS[1] / EPS[0])
    return HigherOrder(False, int(round(order)), tuple(left))


@dataclass
class Profile:
    flat: bool
    ratio: float  # residual after refit / before
    moved: tuple[tuple[str, float], ...]  # the parameters that moved most, (name, fraction of bound)
    converged: bool = True  # False: the refit stopped at its iteration limit
    iterations: int = 0
    message: str = ""


def profile(setup, obs, name: str, free: list[str]) -> Profile:
    """Fix `name` at nominal + δ and refit the `free` robot parameters and all method unknowns."""
    robot = setup.model
    L = robot.reach
    act = {nm: k for k, nm in enumerate(setup.names)}
    base = robot.values
    base[robot.index(name)] += DELTA
    f_idx = np.array([robot.index(nm) for nm in free], dtype=int)
    f_col = np.array([act[nm] for nm in free], dtype=int)
    is_len = [robot.parameter(nm).is_length for nm in free] + [p.is_length for p in setup.unknowns]
    scale = np.array([L if il else 1.0 for il in is_len])
    bound = np.array([LENGTH_BOUND if il else ANGLE_BOUND for il in is_len])  # scaled units
    nu0 = setup.unknown_values.copy()
    x0_si = np.r_[base[f_idx], nu0]
    m = len(free)
    row = np.where(setup.jacobian(obs).row_is_length, 1.0 / L, 1.0)

    def unpack(x):
        si = x0_si + x * scale
        v = base.copy()
        v[f_idx] = si[:m]
        return v, si[m:]

    def fun(x):
        v, nu = unpack(x)
        return setup.residual(obs, v, nu) * row

    def jac(x):
        v, nu = unpack(x)
        MJ = setup.jacobian(obs, v, nu)
        return np.hstack([MJ.robot[:, f_col], MJ.unknowns]) * row[:, None] * scale[None, :]

    r0 = float(np.linalg.norm(fun(np.zeros(m + len(nu0)))))
    if r0 == 0.0:
        return Profile(True, 0.0, (), True, 0, "no effect to refit")
    sol = bounded_lm(fun, jac, np.zeros(m + len(nu0)), -bound, bound, max_iter=MAX_ITER)
    r1 = float(np.linalg.norm(sol.fun))
    frac = np.abs(sol.x[:m]) / bound[:m]
    order = np.argsort(-frac)[:4]
    moved = tuple((free[k], float(frac[k])) for k in order if frac[k] > 1e-3)
    return Profile(r1 <= FLAT_RTOL * r0, r1 / r0, moved, sol.converged, sol.iterations, sol.message)
