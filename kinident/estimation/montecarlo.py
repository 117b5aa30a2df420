"""Monte Carlo trials of simulate → calibrate: what accuracy a method, a pose count and a noise
level buy, which solvers converge, whether the predicted accuracy holds, and what chosen poses
buy over random ones.

Each trial t draws, from np.random.SeedSequence([seed, 3, t]), a true robot (simulate.perturb),
random valid poses — N drawn from a pool of POOL·N valid poses made once, since making valid poses
on a constraint (inverse kinematics for a loop) costs more than a calibration — and the noise; a chosen pose set (if given) is measured on the same
true robot. Every solver fits the same data. The accuracy is the tool-position error against
the truth at VALIDATION_POSES random configurations (drawn once, SeedSequence([seed, 4])); for
joint-readings-only methods up to a rigid motion (a Kabsch registration of the calibrated onto
the true tool points), since no joint reading can tell where the whole arm stands — exactly as
design/accuracy.py predicts it.

Converged: the solver says so and its cost is within CONVERGED_COST (relative) of the cost of
a reference fit started at the true values of the estimated parameters (the held ones where
every fit holds them) — the minimum the data define. This asks whether the
solver found that minimum from the nominal start, whatever the model's adequacy (a ● parameter
left out leaves a systematic residual that no solver should be blamed for).

The estimated set comes from one analysis (at the first trial's nominal poses); each trial checks
that the set still has full rank at its own poses and reanalyses when it does not.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..analysis import analyze
from ..design.accuracy import predict_accuracy, validation_poses
from ..kinematics import tool_pose
from ..methods import JointReadings
from .fit import fit
from .initial import kabsch
from .parameter_set import estimated_set
from .simulate import perturb, simulate
from .summary import monte_carlo_dict

VALIDATION_POSES = 500
POOL = 5  # the random poses of a trial are N of POOL·N valid poses, made once
CONVERGED_COST = 1e-6  # relative excess over the reference fit's cost that still counts as the same minimum


@dataclass
class SolverTrials:
    solver: str
    converged: np.ndarray  # (K,) bool
    iterations: np.ndarray  # (K,)
    fit_rms: np.ndarray  # (K,) m, RMS of the fit's length rows
    validation_rms: np.ndarray  # (K,) m, tool-position error against the truth
    seconds: np.ndarray  # (K,)


@dataclass
class PoseSetTrials:
    name: str  # "random" or "chosen"
    poses: int
    before_rms: np.ndarray  # (K,) m, the starting model's validation error
    predicted_rms: np.ndarray  # (K,) m, design/accuracy.py at the trial's poses
    predicted_p95: np.ndarray
    solvers: list[SolverTrials]
    floor_rms: np.ndarray = None  # (K,) m, the error of the true robot with its held parameters nominal


@dataclass
class MonteCarlo:
    robot: str
    method: str
    trials: int
    poses: int
    errors: object  # quantities.Sizes
    noise: tuple  # (σ_length m, σ_angle rad)
    seed: int
    validation_poses: int
    rigid: bool
    estimated: tuple
    regroupings: tuple
    sets: list[PoseSetTrials]
    seconds: float
    warnings: list = field(default_factory=list)
    angle_rows: bool = False  # the method has rotation rows (pose, general loop)

    def to_dict(self) -> dict:
        """The JSON report (kinident/estimation/summary.py)."""
        return monte_carlo_dict(self)

    def summary(self) -> list[dict]:
        """One row per (pose set, solver): the figures of the report."""
        rows = []
        for s in self.sets:
            for st in s.solvers:
                v = st.validation_rms[st.converged]
                obs_rms = float(np.sqrt(np.mean(v ** 2))) if v.size else float("nan")
                pred = float(np.sqrt(np.mean(s.predicted_rms ** 2)))
                floor = float(np.sqrt(np.mean(s.floor_rms ** 2)))
                both = float(np.hypot(pred, floor))
                rows.append({
                    "poses": s.name, "count": s.poses, "solver": st.solver, "trials": int(len(st.converged)),
                    "converged": float(np.mean(st.converged)),
                    "before_median": float(np.median(s.before_rms)),
                    "before_p95": float(np.percentile(s.before_rms, 95)),
                    "after_median": float(np.median(v)) if v.size else float("nan"),
                    "after_p95": float(np.percentile(v, 95)) if v.size else float("nan"),
                    "after_rms": obs_rms, "predicted_rms": pred,
                    "predicted_over_observed": pred / obs_rms if obs_rms > 0 else float("nan"),
                    "floor_rms": floor, "expected_rms": both,
                    "expected_over_observed": both / obs_rms if obs_rms > 0 else float("nan"),
                    "iterations_median": float(np.median(st.iterations)),
                    "seconds_median": float(np.median(st.seconds))})
        return rows


def tool_error(exp, QV, values, truth, rigid: bool) -> np.ndarray:
    """Per-pose tool-position error (V,) of a robot at `values` against `truth`."""
    zero = np.zeros(len(QV))
    p, _ = tool_pose(exp.model, QV, values, zero)
    t, _ = tool_pose(exp.model, QV, truth, zero)
    if rigid:
        R, c = kabsch(p, t)
        p = p @ R.T + c
    return np.linalg.norm(p - t, axis=1)


def _rms(x):
    return float(np.sqrt(np.mean(x ** 2)))


def _full_rank(exp, obs, names) -> bool:
    MJ = exp.jacobian(exp.simulate(), None, None, names)
    L = exp.model.reach
    col = np.array([L if exp.model.parameter(n).is_length else 1.0 for n in names]
                   + [L if p.is_length else 1.0 for p in exp.unknowns])
    A = np.hstack([MJ.robot, MJ.unknowns]) * np.where(MJ.row_is_length, 1.0 / L, 1.0)[:, None] * col
    s = np.linalg.svd(A, compute_uv=False)
    return bool(s.size == 0 or s[-1] > 1e-8 * s[0]) and A.shape[0] >= A.shape[1]


def run(exp, trials: int, errors, noise, solvers, chosen=None, seed: int = 0, progress=None,
        validation_count: int = VALIDATION_POSES) -> MonteCarlo:
    """K trials on `exp`'s method and pose count (module docstring). `chosen`: an Experiment at
    chosen poses (same method) measured on the same true robots, fitted with the first solver."""
    t0 = time.perf_counter()
    N = exp.n_poses
    QV = validation_poses(exp.model, validation_count, seed)
    rigid = exp.method.observes is JointReadings
    est = estimated_set(analyze(exp))
    names = est.names
    pool = exp.make_poses(POOL * N, np.random.default_rng(np.random.SeedSequence([seed, 8])))
    sets = [("random", None, list(solvers))] + ([("chosen", chosen, [solvers[0]])] if chosen is not None else [])
    store = {name: {"before": [], "pred": [], "p95": [], "floor": [], "solvers": {s: [] for s in sv}}
             for name, _, sv in sets}
    warnings = []
    for t in range(trials):
        if progress:
            progress(f"trial {t + 1}/{trials}")
        rng = np.random.default_rng(np.random.SeedSequence([seed, 3, t]))
        truth = perturb(exp, errors, rng)
        for name, fixed, sv in sets:
            base = pool.subset(np.sort(rng.choice(POOL * N, N, replace=False))) if fixed is None else fixed
            data_exp, obs = simulate(base, truth, noise, rng, fixed_poses=fixed is not None)
            use, uset = names, est
            if not _full_rank(data_exp, obs, use):
                uset = estimated_set(analyze(base))
                use = uset.names
                warnings.append(f"trial {t + 1} ({name} poses): the estimated set lost rank and was reanalysed")
            pa = predict_accuracy(base, use, noise, QV, seed, samples=100)  # the p95 of each trial: ±2%
            rec = store[name]
            rec["pred"].append(pa.rms)
            rec["p95"].append(pa.p95)
            idx = [data_exp.model.index(n) for n in use]
            near = data_exp.model.values  # the held parameters where every fit holds them, the others true
            near[idx] = truth[idx]
            ref = fit(data_exp, obs, use, "lm", "linear", noise, at=(near, data_exp.unknown_values)).solution.cost
            clean_exp, clean = simulate(data_exp, truth, (0.0, 0.0), rng, fixed_poses=True)
            fc = fit(clean_exp, clean, use, "lm", "linear", noise, at=(near, data_exp.unknown_values))
            rec["floor"].append(_rms(tool_error(fc.exp, QV, fc.values, truth, rigid)))
            before = None
            for solver in sv:
                s0 = time.perf_counter()
                f = fit(data_exp, obs, use, solver, "linear", noise, est=uset)
                sec = time.perf_counter() - s0
                if before is None:
                    before = _rms(tool_error(f.exp, QV, f.problem.v0, truth, rigid))
                lr = np.array([u.value == "length" for u in f.exp.row_units] * f.exp.n_poses)
                fit_rms = _rms(f.solution.fun[lr]) * f.exp.model.reach
                ok = f.solution.converged and f.solution.cost <= ref * (1.0 + CONVERGED_COST) + 1e-300
                val = _rms(tool_error(f.exp, QV, f.values, truth, rigid))
                rec["solvers"][solver].append((ok, f.solution.iterations, fit_rms, val, sec))
            rec["before"].append(before)
    out_sets = []
    for name, fixed, sv in sets:
        rec = store[name]
        st = []
        for solver in sv:
            a = rec["solvers"][solver]
            st.append(SolverTrials(solver, np.array([x[0] for x in a]), np.array([x[1] for x in a]),
                                   np.array([x[2] for x in a]), np.array([x[3] for x in a]),
                                   np.array([x[4] for x in a])))
        out_sets.append(PoseSetTrials(name, N if fixed is None else fixed.n_poses, np.array(rec["before"]),
                                      np.array(rec["pred"]), np.array(rec["p95"]), st, np.array(rec["floor"])))
    return MonteCarlo(exp.model.name, exp.method.name, trials, N, errors, tuple(noise), seed, validation_count,
                      rigid, names, tuple(g.text for g in est.regroupings), out_sets, time.perf_counter() - t0,
                      warnings, any(u.value == "angle" for u in exp.row_units))


__all__ = ["CONVERGED_COST", "MonteCarlo", "POOL", "PoseSetTrials", "SolverTrials", "VALIDATION_POSES", "run", "tool_error"]
