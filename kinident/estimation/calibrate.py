"""`kinident.calibrate`: measured data in, the calibrated robot out (the identification
step of modelling, measurement, identification, correction), for every measurement method.

1. The experiment is built once (kinident.experiment, or the convenience form's robot and
   setup); the data's poses are attached to it through the front door (data.py), so the API
   and `identify calibrate` accept and reject the same things.
2. The analysis at the data's own poses decides what is estimated (parameter_set.py); the
   decision is kept with the experiment for the same poses and readings (kept_decision).
3. The fit (fit.py): closed-form starts, a solver on the scaled problem, the covariance and
   the outlier test; with `drop_outliers` the flagged poses leave and the fit is rerun
   (after a fresh analysis of the poses that remain).
4. Held-out poses (`holdout` fraction, or `validate` data) and the residual structure
   (validation.py); the calibrated robot is the user's robot (Method.user_robot).
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, field, fields, replace

import numpy as np

from ..analysis import Analysis, Status
from ..blas import one_blas_thread
from ..errors import InputError
from ..io import same_file
from ..methods import Experiment, JointReadings, plan, split_setup
from ..model import Family, Parameter, Robot, Unit
from ..design.accuracy import PredictedAccuracy, jacobian_basis, predict_accuracy
from ..io.quantities import Noise
from .checks import (calibrated_analysis, goodness, held_out_check, prediction_checks, prior_check, scale_check,
                     score_tests, weakly_determined)
from .data import Measurements, measurements
from .fit import Fit, correlations, covariance, outliers, per_pose
from .parameter_set import FitParameters
from .prior import carrier_sizes
from .procedure import Decision, decide, fit_estimated
from .solvers import LOSSES, SOLVERS, SolveResult
from .summary import calibration_dict
from .validation import Structure, Validation, structure, validate

K_SIGMA = 3.0  # outlier threshold in robust σ (per pose RMS): p ≈ 1e-5 per 3-row pose under normal noise


@dataclass(frozen=True, kw_only=True)
class ParameterEstimate:
    parameter: Parameter
    status: Status | None  # the analysis status at the data's poses (None: a method unknown)
    nominal: float  # SI; for a method unknown its closed-form start
    estimate: float
    sigma: float | None  # None when held at its value
    estimated: bool
    note: str = ""

    @property
    def delta(self) -> float:
        return self.estimate - self.nominal


@dataclass(frozen=True, kw_only=True)
class Calibration:
    """The result of a calibration. Arrays are per pose of the fit (in data order) unless said."""

    robot: Robot  # the calibrated user robot (write it with kinident.io.write_robot)
    experiment: Experiment  # the fit's experiment
    analysis: Analysis  # at the fit's poses
    estimated: FitParameters
    parameters: list[ParameterEstimate]  # the model's active parameters, table order
    unknowns: list[ParameterEstimate]  # the method's own unknowns
    result: SolveResult  # status, message, iterations, cost, optimality, jac (scaled)
    values: np.ndarray  # calibrated model values (SI, model.all_parameter_names order)
    unknown_values: np.ndarray
    covariance: np.ndarray  # SI, [estimated robot parameters, unknowns]
    noise: dict  # estimated from the residual: {"length": m, "angle": rad or None}
    correlations: list  # (name, name, ρ) with |ρ| > 0.95
    rows: np.ndarray  # data-file row of each fit pose (header = row 1), or pose number from 1
    before: np.ndarray  # per-pose residual (length rows, m) at the start
    after: np.ndarray
    before_angle: np.ndarray | None = None
    after_angle: np.ndarray | None = None
    outliers: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))  # their rows
    dropped: bool = False
    validation: Validation | None = None
    structure: list[Structure] = field(default_factory=list)
    predicted: PredictedAccuracy | None = None  # at the data's poses: noise, floor, repeatability
    settings: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    warnings: list = field(default_factory=list)

    @property
    def converged(self) -> bool:
        return self.result.converged

    def to_dict(self) -> dict:
        """The JSON report (kinident/estimation/summary.py)."""
        return calibration_dict(self)

    def parameter(self, name: str) -> ParameterEstimate:
        for p in self.parameters + self.unknowns:
            if name in (p.parameter.name, p.parameter.symbol):
                return p
        raise KeyError(name)


@one_blas_thread  # its products are small: a threaded BLAS on a busy machine made them 5x slower
def calibrate(exp, data, *, validate=None, holdout: float | None = None, solver: str = "lm",
              loss: str = "linear", include_weak: bool = False, k_sigma: float = K_SIGMA, drop_outliers: bool = False,
              angles: str = "rad", log=None, progress=None, method=None, options=None, **setup) -> Calibration:
    """Calibrate the experiment's robot from measured data (see the module docstring).

    `exp`: an `Experiment` (kinident.experiment; its poses are replaced by the data's); or, for
    convenience, a robot built into one with `method`, `options` and `setup` (the keywords of
    `kinident.plan`). `data`: a data file (README: Calibration; joint columns in `angles`), an
    observation at the experiment's own poses, or `Measurements`. `validate`: data measured
    separately, the same kinds; `holdout`: the fraction of the data held out instead. The
    experiment's `noise`, when stated, weights rotation rows against position rows and sets the
    robust losses' scale.
    """
    if solver not in SOLVERS:
        raise InputError(f"unknown solver {solver!r}; choose from {', '.join(SOLVERS)}", "--solver")
    if loss not in LOSSES:
        raise InputError(f"unknown loss {loss!r}; choose from {', '.join(LOSSES)}", "--loss")
    if not (isinstance(k_sigma, (int, float)) and np.isfinite(k_sigma) and k_sigma > 0):
        raise InputError(f"must be a number above 0, got {k_sigma!r}", "--k-sigma")
    if holdout is not None and validate is not None:
        raise InputError("give either --holdout or --validate, not both", "--holdout")
    if not isinstance(exp, Experiment):
        plan_kw, pose_kw = split_setup(setup)
        if pose_kw:
            raise InputError(f"{', '.join(sorted(pose_kw))}: the poses of a calibration are the data's", "--data")
        exp = plan(exp, method, options, **plan_kw)
    elif method is not None or options is not None or setup:
        raise InputError("method, options and setup: given with an Experiment, which already holds them", "experiment")
    meas = measurements(exp, data, angles)
    held = None
    if holdout is not None:
        fit_rows, out = split(meas.experiment, holdout, exp.seed)
        held = replace(meas.subset(out), source=f"{holdout:g} of the data, seed {exp.seed}")
        meas = meas.subset(fit_rows)
    elif validate is not None:
        if isinstance(validate, (str, bytes)) or hasattr(validate, "__fspath__"):
            if meas.source != "arrays" and same_file(meas.source, validate):
                raise InputError(f"{validate} is the --data file: validation needs poses the fit has not seen "
                                 "(measure others, or use --holdout)", "--validate")
        held = measurements(exp, validate, angles)
        if held.source == "arrays":
            held = replace(held, source="separate validation poses")
    if progress:
        progress(f"analysing the {meas.n_poses} data poses")
    decision = kept_decision(exp, meas, include_weak)
    if progress:
        progress(f"fitting {len(decision.parameters.names)} parameters ({solver})")
    f, fit_notes = fit_estimated(meas.experiment, meas.observation, decision, solver, loss, log)
    flagged = outliers(f, k_sigma)
    flagged_rows = meas.rows[flagged]
    dropped = False
    if drop_outliers and flagged.size:
        keep = np.setdiff1d(np.arange(meas.n_poses), flagged)
        if keep.size < max(exp.method.min_poses, 1):
            raise InputError(f"dropping {flagged.size} outliers leaves too few poses", "--drop-outliers")
        meas = meas.subset(keep)
        decision = kept_decision(exp, meas, include_weak)
        f, fit_notes = fit_estimated(meas.experiment, meas.observation, decision, solver, loss, log)
        dropped = True
    settings = dict(solver=solver, loss=loss, include_weak=include_weak, holdout=holdout, k_sigma=k_sigma,
                    seed=exp.seed, data=meas.source)
    return _result(f, decision, [*decision.notes, *fit_notes], meas, flagged_rows, dropped, held, settings)


DECISIONS_KEPT = 4  # decisions an experiment keeps (the last data sets calibrated with it)


def kept_decision(exp: Experiment, meas: Measurements, include_weak: bool) -> Decision:
    """procedure.decide for the data, kept with the user's experiment `exp` (Experiment.memo):
    the decision depends on the data's poses and readings alone (the analysis at
    nominal-consistent poses, never the noise), so calibrating the same poses again (a
    recalibration, another solver or loss) pays for the fit only. Kept only when the data's
    experiment is `exp`'s own setup at the data's poses (what `measurements` makes)."""
    at = meas.experiment
    own = all(getattr(at, f.name) is getattr(exp, f.name) for f in fields(Experiment) if f.name not in _DIGESTED)
    if not own:  # another setup, prior or noise than exp's (Measurements made by hand): not kept
        return decide(at, meas.observation, include_weak)
    digest = hashlib.sha256(repr((include_weak, type(meas.observation).__name__, at.source, at.notes, at.warnings,
                                  at.seed)).encode())
    for a in (at.Q, at.group, at.rod, at.unknown_values, *_arrays(meas.observation)):
        a = np.ascontiguousarray(a)
        digest.update(repr((a.dtype.str, a.shape)).encode())
        digest.update(a.tobytes())
    key = ("decision", digest.hexdigest())
    kept = exp.memo
    if key not in kept:
        decisions = [k for k in kept if k[0] == "decision"]
        for old in decisions[: max(0, len(decisions) - DECISIONS_KEPT + 1)]:
            del kept[old]
        kept[key] = decide(at, meas.observation, include_weak)
    return kept[key]


# the fields of the data's experiment that the digest holds (the others must be exp's own objects)
_DIGESTED = ("Q", "group", "rod", "unknown_values", "source", "notes", "warnings", "seed")


def _arrays(obs) -> list[np.ndarray]:
    """The readings of an observation (a dataclass of arrays: Points, Poses, JointReadings)."""
    return [np.asarray(getattr(obs, f.name)) for f in fields(obs)]


def split(exp, fraction, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(fit rows, held-out rows), drawn with np.random.SeedSequence([seed, 2])."""
    if isinstance(fraction, bool) or not isinstance(fraction, (int, float)) or not 0 < fraction < 1:
        raise InputError(f"must be a fraction between 0 and 1, got {fraction!r}", "--holdout")
    k = int(round(fraction * exp.n_poses))
    if k < 1 or exp.n_poses - k < max(exp.method.min_poses, 1):
        raise InputError(f"holding out {fraction:g} of {exp.n_poses} poses leaves no poses to test or too few "
                         "to fit", "--holdout")
    rng = np.random.default_rng(np.random.SeedSequence([seed, 2]))
    held = np.sort(rng.choice(exp.n_poses, size=k, replace=False))
    return np.setdiff1d(np.arange(exp.n_poses), held), held


def _result(f: Fit, decision: Decision, fit_notes, meas: Measurements, flagged_rows, dropped, held: Measurements | None,
            settings) -> Calibration:
    exp, P, sol, est = f.exp, f.problem, f.solution, decision.parameters
    obs = meas.observation
    cov, s2 = covariance(f)
    sd = np.sqrt(np.diag(cov))
    L = exp.model.reach
    names = list(est.names) + [p.name for p in exp.unknowns]
    pos = {nm: k for k, nm in enumerate(names)}
    relate = {g.carrier.name: g.text for g in est.regroupings}
    params = []
    for p in exp.model.active_parameters:
        k = exp.model.index(p.name)
        on = p.name in pos
        note = relate.get(p.name, "") if on else est.held.get(p.name, "")
        params.append(ParameterEstimate(parameter=p, status=est.statuses.get(p.name), nominal=float(exp.model.values[k]),
                                        estimate=float(f.values[k]), sigma=float(sd[pos[p.name]]) if on else None,
                                        estimated=on, note=note))
    unknowns = [ParameterEstimate(parameter=p, status=None, nominal=float(P.u0[k]), estimate=float(f.unknowns[k]),
                                  sigma=float(sd[len(est.names) + k]), estimated=True, note="method unknown")
                for k, p in enumerate(exp.unknowns)]
    angle_rows = Unit.ANGLE in exp.row_units
    noise = {"length": float(np.sqrt(s2) * L),
             "angle": float(np.sqrt(s2) / P.angle_ratio) if angle_rows else None}
    b, ba = per_pose(exp, exp.residual(obs, P.v0, P.u0))
    a, aa = per_pose(exp, exp.residual(obs, f.values, f.unknowns))
    symbols = {p.name: p.symbol for p in list(exp.model.parameters) + list(exp.unknowns)}
    corr = [(symbols[i], symbols[j], rho) for i, j, rho in correlations(cov, names)]
    validation = None
    if held is not None:
        validation = validate(held.experiment, held.observation, P.v0, f.values, f.unknowns, held.source, held.rows)
    stated = exp.noise
    sigma = stated if stated is not None else Noise(noise["length"], noise["angle"] or noise["length"] / L)
    at = decision.analysis.experiment
    shared = jacobian_basis(at, sigma, seed=exp.seed)  # both predictions' Jacobians, at predict_accuracy's poses
    predicted = predict_accuracy(at, est.names, sigma, seed=exp.seed, prior=carrier_sizes(exp, est),
                                 repeatability=exp.repeatability, basis=shared)
    baseline = predict_accuracy(at, (), sigma, seed=exp.seed, repeatability=exp.repeatability, samples=2, basis=shared)
    length_rms = f.length_rms
    warnings = []
    if not sol.converged:
        warnings.append(f"the {sol.solver} solver did not converge: {sol.message}")
    if len(flagged_rows) and not dropped:
        warnings.append(f"{len(flagged_rows)} outlier pose(s) above {settings['k_sigma']:g}σ (rows "
                        f"{', '.join(str(int(r)) for r in flagged_rows[:12])}{'…' if len(flagged_rows) > 12 else ''}); "
                        "--drop-outliers removes them and refits")
    if P.M <= P.size:
        warnings.append(f"{P.M} residual rows for {P.size} unknowns: the fit is exact, so the noise, the σ "
                        "and the outliers cannot be estimated from the residual; measure more poses")
    if settings["include_weak"] and any(p.estimated and p.status is Status.WEAK for p in params):
        warnings.append("● weak parameters are estimated (--include-weak): their σ is large by nature")
    statuses = {p.name: p.status for p in decision.analysis.parameters}
    if decision.prior_scale:
        warnings.append(f"the common scale of {decision.prior_scale} rests on the tolerance prior alone (no known "
                        f"length pins it): the predicted accuracy, {predicted.rms * 1e3:.3g} mm, is mostly that; give a "
                        "length you know (--fix NAME=VALUE, a measured rod: --rod) or measure with rods of known, "
                        "different lengths (--method multi-rod)")
    warnings += goodness(f, length_rms) + score_tests(f, est, statuses) + scale_check(exp, f.values)
    warnings += prior_check(exp, est, f) + prediction_checks(exp, predicted, baseline)
    warnings += weakly_determined(exp, est, sd[: len(est.names)], carrier_sizes(exp, est),
                                  skip=(decision.prior_setter,) if decision.prior_scale else ())
    re_notes, re_warnings = calibrated_analysis(exp, obs, f.values, f.unknowns, decision)
    warnings += re_warnings + held_out_check(validation if exp.method.observes is not JointReadings else None,
                                             predicted, sigma.length)
    robot = exp.method.user_robot(exp, f.values)
    notes = [f"Tip: {exp.tip}."] + list(f.notes) + list(exp.notes) + list(fit_notes) + re_notes
    if stated is None:
        notes.append(f"no --noise stated: the prior was weighed against the noise the data show "
                     f"({f.sigma_length * 1e6:.3g} µm)" if f.sigma_length else "no --noise stated")
    if held is not None:  # the validation file's own notes (its skipped columns)
        notes += [n for n in held.experiment.notes if n not in notes]
    if any(p.family is Family.BASE for p in est.estimated):
        notes.append("the calibrated robot's base frame is the measuring (tracker) frame's")
    return Calibration(robot=robot, experiment=exp, analysis=decision.analysis, estimated=est, parameters=params,
                       unknowns=unknowns, result=sol, values=f.values, unknown_values=f.unknowns, covariance=cov,
                       noise=noise, correlations=corr, rows=np.asarray(meas.rows), before=b, after=a, before_angle=ba,
                       after_angle=aa, outliers=np.asarray(flagged_rows, dtype=int), dropped=dropped,
                       validation=validation, structure=structure(exp, obs, f.values, f.unknowns), predicted=predicted,
                       settings=settings, notes=notes, warnings=warnings)


__all__ = ["Calibration", "K_SIGMA", "ParameterEstimate", "calibrate", "split"]
