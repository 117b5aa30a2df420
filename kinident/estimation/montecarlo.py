"""Monte Carlo trials of simulate → calibrate: what accuracy a method, a pose count and a noise
level buy, how often a calibration is not worse than the robot it started from, which solvers
converge, whether the predicted accuracy holds, and what chosen poses buy over random ones.
Every trial runs the calibration's own two steps (procedure.py): what the trials score is what
`identify calibrate` does.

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

Not worse: the trial's accuracy after calibration is at most its accuracy before (the starting
model: nominal, with the closed-form frames) — what a user cares about, beside the solver's status.

Trials run in worker processes with `jobs` > 1 (trials.py), each with its own seed, so the result
does not depend on the number of processes.

The estimated set is decided once (procedure.decide, at the nominal poses); each trial checks that
the set still has full rank at its own poses (the scale setter aside: the prior decides it) and
decides again when it does not.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from ..blas import single_thread_blas
from ..design.accuracy import predict_accuracy, workspace_poses
from ..io.quantities import Noise
from ..kinematics import tool_pose
from ..methods import JointReadings
from ..model import Unit
from ..model.parameters import unit_scales
from .fit import fit
from .initial import kabsch
from .prior import carrier_sizes
from .procedure import decide, fit_estimated, scale_setter
from .simulate import perturb, simulate
from .summary import monte_carlo_dict
from .trials import run_trials

VALIDATION_POSES = 500
POOL = 5  # the random poses of a trial are N of POOL·N valid poses, made once
CONVERGED_COST = 1e-6  # relative excess over the reference fit's cost that still counts as the same minimum


@dataclass(frozen=True, kw_only=True)
class SolverTrials:
    solver: str
    converged: np.ndarray  # (K,) bool
    iterations: np.ndarray  # (K,)
    fit_rms: np.ndarray  # (K,) m, RMS of the fit's length rows
    validation_rms: np.ndarray  # (K,) m, tool-position error against the truth
    seconds: np.ndarray  # (K,)


@dataclass(frozen=True, kw_only=True)
class PoseSetTrials:
    name: str  # "random" or "chosen"
    poses: int
    before_rms: np.ndarray  # (K,) m, the starting model's validation error
    predicted_rms: np.ndarray  # (K,) m, design/accuracy.py at the trial's poses: all its parts
    predicted_p95: np.ndarray
    predicted_noise: np.ndarray  # (K,) m, the noise part of it
    predicted_floor: np.ndarray  # (K,) m, the part of the held parameters under the prior
    solvers: list[SolverTrials]
    floor_rms: np.ndarray  # (K,) m, measured: a calibration on the same poses without noise


@dataclass(frozen=True, kw_only=True)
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
    repeatability: float = 0.0  # m, the experiment's; not simulated, so left out of the prediction compared
    task_source: str = ""  # the task poses' file when the accuracy is judged there

    def to_dict(self) -> dict:
        """The JSON report (kinident/estimation/summary.py)."""
        return monte_carlo_dict(self)

    def summary(self) -> list[dict]:
        """One row per (pose set, solver): the figures of the report."""
        rows = []
        for s in self.sets:
            for st in s.solvers:
                v = st.validation_rms
                obs_rms = float(np.sqrt(np.mean(v ** 2))) if v.size else float("nan")
                pred = float(np.sqrt(np.mean(s.predicted_rms ** 2)))
                rows.append({
                    "poses": s.name, "count": s.poses, "solver": st.solver, "trials": int(len(st.converged)),
                    "not_worse": float(np.mean(v <= s.before_rms)), "converged": float(np.mean(st.converged)),
                    "before_median": float(np.median(s.before_rms)),
                    "before_p95": float(np.percentile(s.before_rms, 95)),
                    "after_median": float(np.median(v)) if v.size else float("nan"),
                    "after_p95": float(np.percentile(v, 95)) if v.size else float("nan"),
                    "after_rms": obs_rms, "predicted_rms": pred,
                    "predicted_noise_rms": float(np.sqrt(np.mean(s.predicted_noise ** 2))),
                    "predicted_floor_rms": float(np.sqrt(np.mean(s.predicted_floor ** 2))),
                    "predicted_over_observed": pred / obs_rms if obs_rms > 0 else float("nan"),
                    "floor_rms": float(np.sqrt(np.mean(s.floor_rms ** 2))),
                    "iterations_median": float(np.median(st.iterations)),
                    "seconds_median": float(np.median(st.seconds))})
        return rows


def tool_error(exp, QV, values, truth, rigid: bool) -> np.ndarray:
    """Per-pose tool-position error (V,) of a robot at `values` against `truth`, at the user's
    tool point (Method.validation_model)."""
    zero = np.zeros(len(QV))
    model, values = exp.method.at_user_tool(exp, values)
    _, truth = exp.method.at_user_tool(exp, truth)
    p, _ = tool_pose(model, QV, values, zero)
    t, _ = tool_pose(model, QV, truth, zero)
    if rigid:
        R, c = kabsch(p, t)
        p = p @ R.T + c
    return np.linalg.norm(p - t, axis=1)


def _rms(x):
    return float(np.sqrt(np.mean(x ** 2)))


def _full_rank(exp, obs, names) -> bool:
    MJ = exp.jacobian(exp.simulate(), None, None, names)
    L = exp.model.reach
    col = unit_scales([exp.model.parameter(n) for n in names] + list(exp.unknowns), L)
    A = np.hstack([MJ.robot, MJ.unknowns]) * MJ.row_scale(L)[:, None] * col
    s = np.linalg.svd(A, compute_uv=False)
    return bool(s.size == 0 or s[-1] > 1e-8 * s[0]) and A.shape[0] >= A.shape[1]


def run(exp, trials: int, errors, noise, solvers, chosen=None, seed: int = 0, progress=None,
        validation_count: int = VALIDATION_POSES, jobs: int = 1) -> MonteCarlo:
    """K trials on `exp`'s method and pose count (module docstring). `chosen`: an Experiment at
    chosen poses (same method) measured on the same true robots, fitted with the first solver.
    `jobs`: worker processes for the trials (trials.py); the result does not depend on it."""
    t0 = time.perf_counter()
    exp = replace(exp, noise=Noise(*noise))  # the trials' noise, stated: every fit weighs with it
    chosen = None if chosen is None else replace(chosen, noise=exp.noise)
    N = exp.n_poses
    with single_thread_blas():
        QV = workspace_poses(exp, validation_count, seed)  # the task poses, if given, for truth and prediction
        first = decide(exp, exp.simulate())
        pool = exp.make_poses(POOL * N, np.random.default_rng(np.random.SeedSequence([seed, 8])))
    sets = [("random", None, list(solvers))] + ([("chosen", chosen, [solvers[0]])] if chosen is not None else [])
    context = _Context(exp=exp, errors=errors, noise=noise, sets=sets, pool=pool, QV=QV, first=first, seed=seed,
                       rigid=exp.method.observes is JointReadings)
    records = {name: [] for name, _, _ in sets}  # pose set -> one _SetTrial per trial
    warnings = []
    for trial_sets, trial_warnings in run_trials(_trial, context, trials, jobs, progress):
        for name, record in trial_sets.items():
            records[name].append(record)
        warnings += trial_warnings
    out_sets = []
    for name, fixed, sv in sets:
        rec = records[name]
        st = [SolverTrials(solver=s, converged=_col(rec, s, "converged", bool), iterations=_col(rec, s, "iterations", int),
                           fit_rms=_col(rec, s, "fit_rms"), validation_rms=_col(rec, s, "validation_rms"),
                           seconds=_col(rec, s, "seconds")) for s in sv]
        field_of = lambda f: np.array([getattr(r, f) for r in rec])  # noqa: E731
        out_sets.append(PoseSetTrials(name=name, poses=N if fixed is None else fixed.n_poses,
                                      before_rms=field_of("before"), predicted_rms=field_of("predicted"),
                                      predicted_p95=field_of("predicted_p95"),
                                      predicted_noise=field_of("predicted_noise"),
                                      predicted_floor=field_of("predicted_floor"), solvers=st,
                                      floor_rms=field_of("floor")))
    est = first.parameters
    return MonteCarlo(robot=exp.model.name, method=exp.method.name, trials=trials, poses=N, errors=errors,
                      noise=tuple(noise), seed=seed, validation_poses=len(QV), rigid=context.rigid,
                      estimated=est.names, regroupings=tuple(g.text for g in est.regroupings), sets=out_sets,
                      seconds=time.perf_counter() - t0, warnings=warnings, angle_rows=Unit.ANGLE in exp.row_units,
                      repeatability=float(exp.repeatability),
                      task_source=exp.task_source if exp.task_poses is not None else "")


@dataclass(frozen=True, kw_only=True)
class _Context:
    """What every trial shares: made once, sent once to each worker process."""

    exp: object
    errors: object
    noise: tuple
    sets: list  # (name, fixed experiment or None, solvers)
    pool: object  # the valid poses the random pose sets are drawn from
    QV: np.ndarray  # the validation configurations
    first: object  # the decision at the nominal poses
    seed: int
    rigid: bool


def _trial(c: _Context, t: int) -> tuple[dict, list[str]]:
    """Trial t (its draws from SeedSequence([seed, 3, t]) alone): pose set name -> _SetTrial, and
    its warnings."""
    exp, noise, QV, rigid = c.exp, c.noise, c.QV, c.rigid
    N = exp.n_poses
    rng = np.random.default_rng(np.random.SeedSequence([c.seed, 3, t]))
    truth = perturb(exp, c.errors, rng)
    out, warnings = {}, []
    for name, fixed, sv in c.sets:
        base = c.pool.subset(np.sort(rng.choice(POOL * N, N, replace=False))) if fixed is None else fixed
        data_exp, obs = simulate(base, truth, noise, rng, fixed_poses=fixed is not None)
        decision = c.first
        setter = scale_setter(decision.analysis)
        if not _full_rank(data_exp, obs, [n for n in decision.parameters.names if n != setter]):
            decision = decide(base, base.simulate())
            warnings.append(f"trial {t + 1} ({name} poses): the estimated set lost rank and was decided again")
        est = decision.parameters
        prior = carrier_sizes(base, est)
        # the simulated robots return exactly (no repeatability), so the prediction compared with
        # them leaves it out too; the report says what a real robot adds (MonteCarlo.repeatability)
        pa = predict_accuracy(base, est.names, noise, QV, c.seed, samples=100, prior=prior)  # p95 of a trial: ±2%
        idx = [data_exp.model.index(n) for n in est.names]
        near = data_exp.model.values  # the held parameters where every fit holds them, the others true
        near[idx] = truth[idx]
        ref = fit(data_exp, obs, est.names, "lm", "linear", noise, at=(near, data_exp.unknown_values),
                  prior=prior).solution.cost
        clean_exp, clean = simulate(data_exp, truth, (0.0, 0.0), rng, fixed_poses=True)
        fc = fit(clean_exp, clean, est.names, "lm", "linear", noise, at=(near, data_exp.unknown_values), prior=prior)
        runs, before = {}, None
        for solver in sv:
            s0 = time.perf_counter()
            f, _ = fit_estimated(data_exp, obs, decision, solver)
            sec = time.perf_counter() - s0
            if before is None:
                before = _rms(tool_error(f.exp, QV, f.problem.v0, truth, rigid))
            ok = f.solution.converged and f.solution.cost <= ref * (1.0 + CONVERGED_COST) + 1e-300
            runs[solver] = _SolverRun(converged=ok, iterations=f.solution.iterations,
                                      fit_rms=f.length_rms,
                                      validation_rms=_rms(tool_error(f.exp, QV, f.values, truth, rigid)),
                                      seconds=sec)
        out[name] = _SetTrial(before=before, predicted=pa.rms, predicted_p95=pa.p95, predicted_noise=pa.noise_rms,
                              predicted_floor=pa.floor_rms, floor=_rms(tool_error(fc.exp, QV, fc.values, truth, rigid)),
                              runs=runs)
    return out, warnings


@dataclass(frozen=True, kw_only=True)
class _SolverRun:
    """One solver's fit in one trial."""

    converged: bool
    iterations: int
    fit_rms: float  # m
    validation_rms: float  # m, against the truth
    seconds: float


@dataclass(frozen=True, kw_only=True)
class _SetTrial:
    """One trial on one pose set: what every solver shares, and each solver's run."""

    before: float  # m, the starting model's validation error
    predicted: float
    predicted_p95: float
    predicted_noise: float
    predicted_floor: float
    floor: float
    runs: dict  # solver -> _SolverRun


def _col(records: list, solver: str, field_name: str, dtype=float) -> np.ndarray:
    """One field of one solver's runs over the trials, as an array."""
    return np.array([getattr(r.runs[solver], field_name) for r in records], dtype=dtype)


__all__ = ["CONVERGED_COST", "MonteCarlo", "POOL", "PoseSetTrials", "SolverTrials", "VALIDATION_POSES", "run", "tool_error"]
