"""Finite-move checks: is a parameter identifiable once finite moves are allowed?

The test (docs/analysis.md, "The estimated set"). Fix the tested parameter at nominal ± δ, for
two sizes δ, and refit a given set of robot parameters and all the method's unknowns from
several starts, on the data a nominal robot gives. If the best refit brings the residual down
to the rounding floor, another parameter set reproduces the measurements exactly: the tested
parameter is *absorbed*, and the parameters that moved are named. If every refit stays well
above the floor, it is *identified*. Anything in between, or a refit that stopped at its
iteration limit above the floor, is *undecided*, and says so.

Scaled units throughout (lengths in units of the reach L, residual rows in units of L). The
thresholds, per residual row (RMS):
- FLOOR = 1e-12: a refit at or below it is exact. Rounding in a 30-step chain of residuals of
  size ~L is ~1e-16 per row (measured: 8e-17 on the PUMA fixed-point refits), so this leaves
  four orders of magnitude for the optimiser's last steps.
- GAP = 100: a refit above GAP·FLOOR = 1e-10 per row at the larger δ is clearly not exact. A
  first-order identifiable parameter leaves ~δ·σ (here ≥ 1e-5); a second-order one ~δ² ≥ 1e-6;
  a third-order one ~δ³ ≥ 2.7e-8 at δ = 3e-3.
- DELTAS = (1e-3, 3e-3) (1.1 mm and 3.3 mm on a 1.1 m arm, 1 and 3 mrad): finite, yet small
  enough that partners which must move like √δ (the scale absorbed through a wrist angle) stay
  inside the trust region.
- The trust region is ±0.1 rad for angles (and gains) and ±5% of L for lengths, as before: a
  fixed-point refit without it can collapse the robot onto the point (a trivial solution).
- STARTS = 2 at the larger δ: from nominal, and from a random offset of 30% of the trust region
  (a fixed generator: the same input gives the same verdicts); from nominal at the smaller δ.

All problems are solved together (lsq.batched_lm): one evaluation walks the chain once for
every problem, each pose repeated per problem with its own parameter vector (`walk` takes one
vector per pose). A method whose unknowns belong to pose groups (the contact methods' points)
gets each problem's own copy of them through the group labels; this is verified numerically
before it is used (the plane method takes one plane per group there), and any other method is
evaluated problem by problem.

Poses. The refits run on a D-optimal subset of the poses (refit_poses.py). A parameter
identified on a subset is identified on all poses (every exact solution for all poses is one
for the subset); an absorbed one is confirmed by evaluating its solution on all poses, chunk by
chunk; a test left undecided on the subset runs again on the subset's spread candidates.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..kinematics import tool_points
from ..model.parameters import unit_scales
from . import factor as fac
from .lsq import MAX_ITERATIONS, REACHED_FLOOR, batched_lm
from .refit_poses import RefitPoses, refit_poses
from .status import FiniteMoves

DELTAS = (1e-3, 3e-3)
FLOOR = 1e-12
GAP = 100.0
ANGLE_BOUND = 0.1
LENGTH_BOUND = 0.05
STARTS = 2
START_FRACTION = 0.3
MAX_ITER = 100
DOUBT = 0.5  # a run stopped at the limit below half the best converged leftover may be heading lower
MOVED = 1e-3  # a parameter moved to absorb if its move is ≥ 0.1% of the largest (scaled): a scale moves ~δ²
BATCH_POSES = 50_000  # problems × poses per stacked walk (a few MB per step)


@dataclass
class Test:
    """Fix `name` (a free robot parameter or a method unknown) and refit `free` + unknowns."""

    name: str
    free: tuple[str, ...]


@dataclass
class Verdict:
    name: str
    verdict: FiniteMoves
    absorbed_by: tuple[str, ...] = ()
    leftover: tuple = ()  # ((δ, sign, best RMS leftover per row), ...)
    status: int = REACHED_FLOOR
    message: str = ""
    iterations: int = 0
    converged: bool = True
    scale: tuple[str, ...] = ()  # among absorbed_by: lengths moved as one common scale (move ∝ nominal)
    solution: tuple = ()  # absorbed: (robot values (P,), unknown values (m,)), SI, of the exact refit


class _Problems:
    """The stacked refit problems of a list of tests, and their evaluation."""

    def __init__(self, exp, tests: list[Test]):
        self.exp = exp
        self.unknown_names = [p.name for p in exp.unknowns]
        robot_names = []
        for t in tests:
            for nm in (t.name, *t.free):
                if nm in exp.names and nm not in robot_names:
                    robot_names.append(nm)
        self.cols = robot_names
        self.m = len(exp.unknowns)
        L = exp.model.reach
        self.L = L
        by = {p.name: p for p in exp.free}
        params = [by[nm] for nm in robot_names] + list(exp.unknowns)
        unit_len = [p.is_length for p in params]
        self.scale = unit_scales(params, L)
        self.bound = np.array([LENGTH_BOUND if il else ANGLE_BOUND for il in unit_len])
        self.index = np.array([exp.model.index(nm) for nm in robot_names], dtype=int)
        rng = np.random.default_rng(20240611)
        names = robot_names + self.unknown_names
        pos = {nm: k for k, nm in enumerate(names)}
        u = len(names)
        shift, free, x0, owner = [], [], [], []
        for ti, t in enumerate(tests):
            mask = np.zeros(u, dtype=bool)
            mask[[pos[nm] for nm in t.free]] = True
            mask[len(robot_names):] = True
            mask[pos[t.name]] = False
            offsets = [np.zeros(u)]
            while len(offsets) < STARTS:  # opposite pairs of random offsets
                o = rng.uniform(-1.0, 1.0, u) * START_FRACTION * self.bound
                offsets += [o, -o]
            offsets = offsets[:STARTS]
            for size in DELTAS:
                for sign in (1.0, -1.0):
                    for o in (offsets if size == max(DELTAS) else offsets[:1]):
                        s = np.zeros(u)
                        s[pos[t.name]] = sign * size
                        shift.append(s)
                        free.append(mask)
                        x0.append(np.where(mask, o, 0.0))
                        owner.append((ti, size, sign))
        self.shift = np.array(shift)  # scaled displacement of the tested parameter
        self.free = np.array(free)
        self.x0 = np.array(x0)
        self.owner = owner
        self.names = names

    # -- values ---------------------------------------------------------------------------
    def values(self, x: np.ndarray, rows: np.ndarray):
        """SI robot values (k, P) and unknowns (k, m) of problems `rows` at x (k, u)."""
        z = (x + self.shift[rows]) * self.scale
        V = np.tile(self.exp.model.values, (len(rows), 1))
        V[:, self.index] += z[:, : len(self.cols)]
        U = self.exp.unknown_values[None, :] + z[:, len(self.cols):]
        return V, U


class _Evaluator:
    """cost, JᵀJ, Jᵀr of problems at some poses, all problems in one walk where possible."""

    def __init__(self, problems: _Problems, exp):
        self.P = problems
        self.exp = exp
        self.obs = exp.simulate()
        n = exp.n_poses
        self.rows_per_pose = exp.rows_per_pose
        self.M = n * exp.rows_per_pose
        self.row = fac.row_scale(exp, self.M, problems.L)
        self.batch = max(1, BATCH_POSES // max(n, 1))
        self._stacks: dict[int, tuple] = {}
        self.stackable = self._check_stacking()
        self.fixed_unknown_columns = self._constant_unknown_columns() if self.stackable and problems.m else None

    def _stack(self, k: int):
        """The experiment repeated k times, each copy with its own unknowns (group labels)."""
        if k not in self._stacks:
            e, n = self.exp, self.exp.n_poses
            rows = np.tile(np.arange(n), k)
            groups = int(e.group.max()) + 1 if n else 1
            st = e.subset(rows)
            st = replace(st, group=e.group[rows] + groups * np.repeat(np.arange(k), n))
            self._stacks[k] = (st, self.obs.subset(rows))
        return self._stacks[k]

    def _check_stacking(self) -> bool:
        """Do two stacked copies with different values give each copy's own residual?"""
        P = self.P
        rng = np.random.default_rng(7)
        x = rng.uniform(-1, 1, (2, len(P.names))) * 1e-3
        rows = np.array([0, min(1, len(P.shift) - 1)])
        try:
            V, U = P.values(x, rows)
            st, obs = self._stack(2)
            n = self.exp.n_poses
            r = st.residual(obs, np.repeat(V, n, axis=0), U.reshape(-1))
            one = [self.exp.residual(self.obs, V[b], U[b]) for b in range(2)]
            return r.shape == (2 * self.M,) and np.allclose(r.reshape(2, -1), np.stack(one), rtol=1e-12,
                                                            atol=1e-14 * P.L)
        except (ValueError, IndexError):  # unknowns that are not per group (a single plane)
            return False

    def _constant_unknown_columns(self):
        """The unknowns' columns, if they do not depend on the values (the contact methods' −I
        pattern): then they are computed once, not once per problem and iteration."""
        e, P = self.exp, self.P
        rng = np.random.default_rng(11)
        cols = []
        for scale in (0.0, 1e-2):
            x = rng.uniform(-1, 1, (1, len(P.names))) * scale
            V, U = P.values(x, np.array([0]))
            p = tool_points(e.model, e.method.readings(e), V[0], e.rod)[0]
            cols.append(e.method.unknown_columns(e, self.obs, V[0], U[0], p))
        return cols[0] if np.array_equal(cols[0], cols[1]) else None

    def __call__(self, x: np.ndarray, rows: np.ndarray, jac: bool = True):
        out_c, out_H, out_g = [], [], []
        step = self.batch if self.stackable else 1
        for s in range(0, len(rows), step):
            c, H, g = self._block(x[s:s + step], rows[s:s + step], jac)
            out_c.append(c)
            out_H.append(H)
            out_g.append(g)
        return np.concatenate(out_c), np.concatenate(out_H), np.concatenate(out_g)

    def _block(self, x, rows, jac=True):
        P, e, n = self.P, self.exp, self.exp.n_poses
        k = len(rows)
        V, U = P.values(x, rows)
        if self.stackable:
            st, obs = self._stack(k)
            Vp = np.repeat(V, n, axis=0)
            Ustack = U.reshape(-1)
            r = st.residual(obs, Vp, Ustack).reshape(k, self.M)
            if not jac:
                return self._finish(r, None, rows)
            # Method.jacobian's own steps, with the unknowns' columns taken per problem (each
            # problem's block of the stacked unknown columns is all that is non-zero).
            method = e.method
            p, Jp, Jr_, w = tool_points(st.model, method.readings(st), Vp, st.rod, rotation=method.rotation_rows,
                                         names=P.cols)
            J = method.tool_rows(st, obs, Vp, Ustack, Jp, Jr_, w).reshape(k, self.M, -1)
            if P.m:
                if self.fixed_unknown_columns is not None:
                    Jn = np.broadcast_to(self.fixed_unknown_columns, (k, *self.fixed_unknown_columns.shape))
                else:
                    Jn = np.stack([method.unknown_columns(e, self.obs, V[b], U[b], p[b * n:(b + 1) * n])
                                   for b in range(k)])
                J = np.concatenate([J, Jn], axis=2)
        else:
            rs, Js = [], []
            for b in range(k):
                rs.append(e.residual(self.obs, V[b], U[b]))
                MJ = e.jacobian(self.obs, V[b], U[b], names=P.cols)
                Js.append(np.hstack([MJ.robot, MJ.unknowns]))
            r, J = np.stack(rs), np.stack(Js)
        return self._finish(r, J, rows)

    def _finish(self, r, J, rows):
        r = r * self.row[None, :]
        cost = 0.5 * np.einsum("bm,bm->b", r, r)
        if J is None:
            return cost, None, None
        J = J * (self.row[None, :, None] * (self.P.scale[None, None, :] * self.P.free[rows][:, None, :]))
        Jt = np.swapaxes(J, 1, 2)
        return cost, Jt @ J, (Jt @ r[:, :, None])[:, :, 0]


def run(exp, tests: list[Test], progress=None, poses: RefitPoses | None = None) -> list[Verdict]:
    """The verdict of every test (see the module docstring), refitted on `poses` (default: the
    D-optimal subset for the tests' free parameters, refit_poses.py). Tests left undecided on
    that subset run again on its spread candidates."""
    if not tests:
        return []
    if poses is None:
        poses = refit_poses(exp, [nm for t in tests for nm in t.free])
    out = _run_on(exp, tests, poses.exp, poses.partial, progress)
    again = [i for i, v in enumerate(out) if v.verdict is FiniteMoves.UNDECIDED]
    if again and poses.spread is not None:
        redo = _run_on(exp, [tests[i] for i in again], poses.spread, poses.spread.n_poses < exp.n_poses, progress)
        for i, v in zip(again, redo):
            out[i] = v
    return out


def _run_on(exp, tests: list[Test], sub, partial: bool, progress=None) -> list[Verdict]:
    P = _Problems(sub, tests)
    ev = _Evaluator(P, sub)
    lower, upper = -np.tile(P.bound, (len(P.shift), 1)), np.tile(P.bound, (len(P.shift), 1))
    floor_cost = 0.5 * FLOOR ** 2 * ev.M
    if progress is not None:
        progress(f"finite-move checks: {len(tests)} parameters, {len(P.shift)} refits on {sub.n_poses} poses")
    res = batched_lm(ev, P.x0, lower, upper, P.free, floor_cost, max_iter=MAX_ITER)
    rms = np.sqrt(2.0 * res.cost / max(ev.M, 1))
    out = []
    for ti, t in enumerate(tests):
        runs: dict = {}
        for b in (b for b, (o, _, _) in enumerate(P.owner) if o == ti):
            runs.setdefault(P.owner[b][1:], []).append(b)
        out.append(_verdict(exp, t, P, res, rms, runs, partial))
    return out


def _verdict(exp, t: Test, P: _Problems, res, rms, runs: dict, partial: bool) -> Verdict:
    """runs: (δ, sign) -> the problems (one per start). A run at the floor is a certificate of an
    exact dependency. Otherwise each (δ, sign) is judged by its best converged run, unless a run
    that stopped at the iteration limit got lower (it might have been on its way to the floor)."""
    best = {key: min(bs, key=lambda k: rms[k]) for key, bs in runs.items()}
    leftover = tuple((size, sign, float(rms[b])) for (size, sign), b in sorted(best.items()))
    exact = [b for b in best.values() if rms[b] <= FLOOR]
    if exact:
        b = max(exact, key=lambda k: (P.owner[k][1], -k))  # the larger δ (clearer moves), first start
        movers = _movers(P, res.x[b])
        if partial and not _exact_on_all(exp, P, res.x[b:b + 1], np.array([b])):
            return Verdict(t.name, FiniteMoves.UNDECIDED, movers, leftover, int(res.status[b]),
                           "exact on a subset of the poses only", int(res.iterations[b]), True)
        V, U = P.values(res.x[b:b + 1], np.array([b]))
        return Verdict(t.name, FiniteMoves.ABSORBED, movers, leftover, int(res.status[b]), res.message(b),
                       int(res.iterations[b]), True, _common_scale(exp, P, res.x[b], movers),
                       (tuple(V[0].tolist()), tuple(U[0].tolist())))
    big = max(DELTAS)
    doubtful = []
    for (size, sign), bs in runs.items():
        conv = [b for b in bs if res.status[b] != MAX_ITERATIONS]
        if not conv or rms[best[(size, sign)]] < DOUBT * min(rms[b] for b in conv):
            doubtful.append(best[(size, sign)])
    clear = all(rms[best[(big, s)]] > GAP * FLOOR for s in (1.0, -1.0))
    worst = max(best.values(), key=lambda k: res.iterations[k])
    if clear and not doubtful:
        return Verdict(t.name, FiniteMoves.IDENTIFIED, (), leftover, int(res.status[worst]), res.message(worst),
                       int(res.iterations[worst]), True)
    b = doubtful[0] if doubtful else min((best[(big, s)] for s in (1.0, -1.0)), key=lambda k: rms[k])
    msg = res.message(b) if doubtful else "the refit ended between the floor and a clear leftover"
    return Verdict(t.name, FiniteMoves.UNDECIDED, _movers(P, res.x[b]), leftover, int(res.status[b]), msg,
                   int(res.iterations[b]), not doubtful)


def _movers(P: _Problems, x: np.ndarray) -> tuple[str, ...]:
    a = np.abs(x)
    top = a.max(initial=0.0)
    if top <= 0:
        return ()
    # Largest move first; moves equal to 3 digits (θ2 and θ3 both 2·tool_y) keep the parameter
    # order, so that refit rounding does not reorder the report.
    order = [k for k in np.argsort(-np.round(a / top, 3), kind="stable") if a[k] >= MOVED * top and a[k] > 1e3 * FLOOR]
    return tuple(P.names[k] for k in order)


SCALE_RTOL = 1e-4  # moves proportional to nominal lengths to this are one scale (a finite-move solution)


def _common_scale(exp, P: _Problems, x: np.ndarray, movers) -> tuple[str, ...]:
    """The movers that are lengths moved in proportion to their nominal values (robot lengths
    and the method's length unknowns), if at least two share the largest such group."""
    nominal = np.r_[exp.model.values[P.index], exp.unknown_values]
    si = x * P.scale
    names = P.names
    cand = [k for k, nm in enumerate(names) if nm in movers and P.bound[k] == LENGTH_BOUND and nominal[k] != 0]
    if len(cand) < 2:
        return ()
    ratio = {k: si[k] / nominal[k] for k in cand}
    best: list[int] = []
    for k in cand:
        group = [j for j in cand if abs(ratio[j] - ratio[k]) <= SCALE_RTOL * abs(ratio[k])]
        if len(group) > len(best):
            best = group
    return tuple(names[k] for k in best) if len(best) >= 2 else ()


def _exact_on_all(exp, P: _Problems, x: np.ndarray, rows: np.ndarray) -> bool:
    """Is the refit solution exact on every pose of the experiment (chunked)?"""
    V, U = P.values(x, rows)
    total, M = 0.0, 0
    for sl in fac.pose_chunks(exp.n_poses, exp.rows_per_pose):
        sub = exp.subset(np.arange(sl.start, sl.stop))
        r = sub.residual(sub.simulate(), V[0], U[0]) * fac.row_scale(exp, (sl.stop - sl.start) * exp.rows_per_pose,
                                                                      P.L)
        total += float(r @ r)
        M += r.size
    return np.sqrt(total / max(M, 1)) <= FLOOR


__all__ = ["DELTAS", "FLOOR", "GAP", "Test", "Verdict", "run"]
