"""Plots (matplotlib, imported only here and only when a plot is drawn): every figure function
takes plain numbers and labels and returns a matplotlib Figure with a title, axis labels and
units; `save` writes it as a PNG (no timestamp or version in it: the same data give the same
bytes), `png_bytes` gives the PNG for an HTML page.

- analyze: `singular_values_figure` (log scale, the rank tolerance drawn), `status_figure`
  (status and incremental rank per parameter, in table order), `rank_sweep_figure`.
- poses: `coverage_figure` (joint histograms, chosen against candidates), `criterion_figure`
  (the criterion against the count, with the random-pose baseline).
- calibration: `residuals_figure` (before/after: histogram and per pose), `parameters_figure`
  (Δ ± σ per parameter, one panel per unit).
- Monte Carlo: `validation_rms_figure` (per solver), `predicted_observed_figure`.

Lengths are shown in mm and angles in mrad or degrees, as calibration reports usually do; the
scaled (dimensionless) quantities of the analysis say so in their labels.
"""
from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np

from ..analysis import Status
from ..design import SOURCES
from ..io import write_bytes

DPI = 100  # figures are sized in inches for this: 8 in -> 800 px, 10-11 pt text stays legible
STATUS_COLOURS = {"identifiable": "#2e7d32", "weak": "#ef6c00", "combination": "#1565c0",
                  "unidentifiable": "#c62828", "computed": "#757575", "known": "#6a1b9a"}
DISPLAY = {"m": (1e3, "mm"), "rad": (1e3, "mrad"), "": (1e3, "×10⁻³")}  # SI unit -> (factor, shown unit)


def _figure(width: float, height: float, rows: int = 1, cols: int = 1, **kw):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False, **kw)
    return fig, axes


def save(fig, path) -> Path:
    """Write `fig` as a PNG (deterministic: no software or date metadata), atomically and
    never over a folder (`kinident.io.write_bytes`)."""
    write_bytes(png_bytes(fig), str(path), "path")
    return Path(path)


def png_bytes(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


# -- analyze -----------------------------------------------------------------------------------
ROUNDING = 1e-13  # of σ_max: below this a singular value is rounding (√M·eps ~ 1e-14 for 10⁴ rows)


def singular_values_figure(sigma, rtol: float, title: str, reach: float | None = None):
    """Scaled singular values on a log scale, the rank tolerance rtol·σ_max as a line. Values at
    rounding level (below ROUNDING·σ_max, or 0) are drawn on the floor line 1e-15·σ_max: their
    digits depend on the BLAS build, so the picture does not show them."""
    s = np.sort(np.asarray(sigma, dtype=float))[::-1]
    fig, ax = _figure(8, 4.5)
    ax = ax[0, 0]
    if s.size == 0 or s[0] <= 0:
        ax.text(0.5, 0.5, "no singular values", ha="center", transform=ax.transAxes)
        return fig
    tol = rtol * s[0]
    floor = 1e-15 * s[0]
    k = np.arange(1, s.size + 1)
    above, noise = s > tol, s < ROUNDING * s[0]
    ax.semilogy(k[above], s[above], "o", color="#1565c0", label=f"above the tolerance ({int(above.sum())}: the rank)")
    mid = ~above & ~noise
    if mid.any():
        ax.semilogy(k[mid], s[mid], "o", mfc="none", color="#c62828", label=f"below the tolerance ({int(mid.sum())})")
    if noise.any():
        ax.semilogy(k[noise], np.full(int(noise.sum()), floor), "o", mfc="none", color="#c62828", alpha=0.6,
                    label=f"≈0, rounding level ({int(noise.sum())}), drawn at 1e-15·σ_max")
    ax.axhline(tol, ls="--", color="black", lw=1, label=f"rank tolerance {rtol:g}·σ_max")
    ax.set_xlabel("index k of the singular value (largest first)")
    scale = f"lengths in units of L = {reach:.4g} m, angles in rad" if reach else "dimensionless"
    ax.set_ylabel(f"σ_k of the scaled Jacobian\n({scale})")
    ax.set_title(title)
    ax.set_xlim(0.3, s.size + 0.7)
    ax.set_ylim(floor / 3, s[0] * 3)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(loc="lower left", fontsize=9)
    return fig


def status_figure(symbols, statuses, ranks, title: str):
    """One bar per parameter in table order (top to bottom): its length the incremental rank
    after it, its colour and mark its status."""
    n = len(symbols)
    fig, ax = _figure(8, 1.3 + 0.24 * n)
    ax = ax[0, 0]
    y = np.arange(n)
    colours = [STATUS_COLOURS[s] for s in statuses]
    ax.barh(y, ranks, color=colours, height=0.7)
    for yi, r, s in zip(y, ranks, statuses):
        ax.text(r + 0.15, yi, Status(s).mark, va="center", fontsize=9, color=STATUS_COLOURS[s])
    ax.set_yticks(y, list(symbols), fontsize=9)
    ax.invert_yaxis()
    ax.set_xlabel("rank after adding the parameter (first order, table order)")
    ax.set_ylabel("parameter")
    ax.set_title(title)
    ax.set_xlim(0, max(max(ranks, default=0), 1) + 1.5)
    from matplotlib.patches import Patch

    seen = [s for s in STATUS_COLOURS if s in set(statuses)]
    ax.legend(handles=[Patch(color=STATUS_COLOURS[s], label=f"{Status(s).mark} {s}") for s in seen], loc="upper right",
              fontsize=9)  # the bars grow downwards: the top right is free
    ax.grid(True, axis="x", alpha=0.3)
    return fig


def rank_sweep_figure(counts, ranks, unknowns: int, title: str):
    fig, ax = _figure(8, 4.5)
    ax = ax[0, 0]
    ax.plot(counts, ranks, "o-", color="#1565c0", label="first-order rank of the first k poses")
    ax.axhline(unknowns, ls=":", color="black", label=f"unknown robot parameters ({unknowns})")
    ax.set_xlabel("number of poses k")
    ax.set_ylabel("rank (identifiable combinations)")
    ax.set_title(title)
    ax.set_ylim(0, unknowns + 1)
    if len(counts) and max(counts) / max(min(counts), 1) > 20:
        ax.set_xscale("log")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize=9)
    return fig


# -- poses -------------------------------------------------------------------------------------
def coverage_figure(chosen, candidates, names, kinds, limits, title: str, bins: int | None = None):
    """Per joint: histogram of the candidates' values (density, grey) and of the chosen poses';
    revolute joints in degrees, prismatic in mm. Bins: 2·√(chosen) (6 to 24), so that the
    chosen poses' histogram is not all spikes."""
    chosen, candidates = np.atleast_2d(chosen), np.atleast_2d(candidates)
    bins = bins or int(np.clip(round(2 * math.sqrt(chosen.shape[0])), 6, 24))
    n = len(names)
    cols = min(3, n)
    rows = math.ceil(n / cols)
    fig, axes = _figure(3.2 * cols, 2.6 * rows + 0.6, rows, cols)
    for i in range(rows * cols):
        ax = axes[i // cols, i % cols]
        if i >= n:
            ax.set_axis_off()
            continue
        f, unit = (180.0 / math.pi, "°") if kinds[i] == "R" else (1e3, "mm")
        lo, hi = limits[i] * f
        edges = np.linspace(lo, hi, bins + 1)
        ax.hist(candidates[:, i] * f, bins=edges, density=True, color="#bdbdbd", label="candidates")
        ax.hist(chosen[:, i] * f, bins=edges, density=True, histtype="step", lw=2, color="#1565c0", label="chosen")
        ax.set_title(names[i], fontsize=10)
        ax.set_xlabel(f"joint value ({unit})", fontsize=9)
        ax.set_ylabel(f"density (1/{unit})", fontsize=9)
        ax.tick_params(labelsize=8)
    fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="outside lower center", ncols=2, fontsize=9)
    fig.suptitle(title)
    return fig


def criterion_figure(curve, label: str, title: str):
    """`curve`: a `design.CriterionCurve` (counts, greedy, random median and band, chosen)."""
    fig, ax = _figure(8, 4.5)
    ax = ax[0, 0]
    ax.fill_between(curve.counts, curve.random_low, curve.random_high, color="#bdbdbd", alpha=0.6,
                    label=f"random sets, 10–90 % ({curve.random_sets} per count)")
    ax.plot(curve.counts, curve.random_median, "--", color="#616161", label="random sets, median")
    ax.plot(curve.counts, curve.greedy, "-", color="#1565c0", label="greedy selection")
    ax.plot([curve.chosen_count], [curve.chosen_value], "*", ms=14, color="#c62828",
            label=f"chosen (after exchange): {curve.chosen_value:.4g}")
    ax.set_xlabel("number of poses")
    ax.set_ylabel(label)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize=9)
    return fig


# -- the figures of a result ------------------------------------------------------------------
# The file stems each function below may give (`--plots` checks every one before the work).
FIGURE_STEMS = {"analysis": ("singular-values", "status", "rank-vs-poses"), "selection": ("coverage", "criterion"),
                "calibration": ("residuals", "parameters"),
                "monte_carlo": ("validation-random", "validation-chosen", "predicted-observed")}


def analysis_figures(a, sweep=None) -> dict:
    """{file stem: Figure} for an `Analysis` (and a `RankSweep`, if any)."""
    e = a.experiment
    name = f"{a.robot} / {a.method}, {a.poses} poses"
    reach = e.model.reach if e is not None else None
    n = sum(p.status not in (Status.KNOWN, Status.COMPUTED) for p in a.parameters)
    figs = {"singular-values": singular_values_figure(a.singular_values, a.rank_tolerance,
                                                      f"Singular values: {name} (rank {a.rank} of {n})", reach),
            "status": status_figure([p.symbol for p in a.parameters], [p.status.value for p in a.parameters],
                                    [p.rank for p in a.parameters], f"Status per parameter: {name}")}
    if sweep is not None:
        figs["rank-vs-poses"] = rank_sweep_figure(sweep.counts, sweep.ranks, sweep.unknowns,
                                                  f"Rank against the number of poses: {a.robot} / {a.method}")
    return figs


def selection_figures(sel, curve=None) -> dict:
    """{file stem: Figure} for a `Selection` (and its `CriterionCurve`, if any)."""
    chosen, cands = sel.experiment, sel.candidates
    joints = chosen.model.joints
    sensed = [i for i, j in enumerate(joints) if not j.passive]
    names = [joints[i].name or f"q{i + 1}" for i in sensed]
    limits = chosen.model.limits[sensed]
    title = (f"Joint coverage: {sel.count} chosen poses against {sel.n_candidates} candidates "
             f"({chosen.model.name} / {chosen.method.name})")
    kinds = [joints[i].type for i in sensed]
    figs = {"coverage": coverage_figure(chosen.Q[:, sensed], cands.Q[:, sensed], names, kinds, limits, title)}
    if curve is not None:
        label = f"{curve.criterion} (scaled, dimensionless)\n{SOURCES[curve.criterion].split(':')[0]}"
        figs["criterion"] = criterion_figure(curve, label, f"{curve.criterion} against the number of poses: "
                                             f"{chosen.model.name} / {chosen.method.name}")
    return figs


def write_figures(figures: dict, folder, prefix: str = "") -> list[Path]:
    """Save {stem: Figure} as PNGs in `folder` (`prefix` + stem + .png); the paths written."""
    folder = Path(folder)
    return [save(fig, folder / f"{prefix}{stem}.png") for stem, fig in figures.items()]


# -- calibration and Monte Carlo (the data come from the estimation layer) -----------------------
def _display(unit: str) -> tuple[float, str]:
    if unit not in DISPLAY:
        raise ValueError(f"unit must be one of {', '.join(repr(u) for u in DISPLAY)}, got {unit!r}")
    return DISPLAY[unit]


def _display_for(unit: str, values) -> tuple[float, str]:
    """`_display`, but micrometres for lengths all below 1 mm (calibrated accuracies are tens of
    µm: 0.016 mm on an axis reads worse than 16 µm)."""
    v = np.abs(np.asarray(values, dtype=float))
    v = v[np.isfinite(v)]
    if unit == "m" and v.size and v.max() < 1e-3:
        return 1e6, "µm"
    return _display(unit)


def _norms(r) -> np.ndarray:
    r = np.asarray(r, dtype=float)
    return np.linalg.norm(r, axis=1) if r.ndim == 2 else np.abs(r)


def residuals_figure(before, after, title: str, unit: str = "m", bins: int = 30):
    """Residuals before and after a calibration: per-pose residual norms (N,) or residual rows
    (N, k) in SI `unit`; a histogram and the value per pose."""
    f, shown = _display(unit)
    b, a = _norms(before) * f, _norms(after) * f
    fig, axes = _figure(11, 4.2, 1, 2)
    ax1, ax2 = axes[0]
    edges = np.linspace(0.0, max(b.max(initial=0.0), a.max(initial=0.0)) * 1.02 or 1.0, bins + 1)
    ax1.hist(b, bins=edges, color="#ef6c00", alpha=0.6, label=f"before (RMS {np.sqrt(np.mean(b ** 2)):.3g} {shown})")
    ax1.hist(a, bins=edges, color="#1565c0", alpha=0.7, label=f"after (RMS {np.sqrt(np.mean(a ** 2)):.3g} {shown})")
    ax1.set_xlabel(f"residual per pose ({shown})")
    ax1.set_ylabel("poses")
    ax1.set_title("distribution")
    ax1.legend(fontsize=9)
    k = np.arange(1, b.size + 1)
    ax2.plot(k, b, ".", color="#ef6c00", label="before")
    ax2.plot(k, a, ".", color="#1565c0", label="after")
    ax2.set_xlabel("pose")
    ax2.set_ylabel(f"residual ({shown})")
    ax2.set_title("per pose")
    ax2.legend(fontsize=9)
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    fig.suptitle(title)
    return fig


def parameters_figure(symbols, delta, sigma, units, title: str):
    """Δ ± σ per parameter (SI values, `units` per parameter: 'm', 'rad' or '' for gains), one
    panel per unit so that metres and radians never share an axis."""
    delta, sigma = np.asarray(delta, dtype=float), np.asarray(sigma, dtype=float)
    groups = [u for u in DISPLAY if u in set(units)]
    heights = [max(1.5, 0.28 * sum(1 for x in units if x == u) + 0.8) for u in groups]
    fig, axes = _figure(8, sum(heights) + 0.8, len(groups), 1, gridspec_kw={"height_ratios": heights})
    for ax, u in zip(axes[:, 0], groups):
        f, shown = DISPLAY[u]
        idx = [i for i, x in enumerate(units) if x == u]
        y = np.arange(len(idx))
        d, sd = delta[idx] * f, sigma[idx] * f
        ax.errorbar(d, y, xerr=sd, fmt="o", color="#1565c0", ecolor="#616161", capsize=3)
        ax.axvline(0.0, color="black", lw=0.8)
        # σ as text too: after a good calibration it is far smaller than Δ and the bar is a dot.
        lo, hi = min(d.min(initial=0.0), 0.0), max(d.max(initial=0.0), 0.0)
        for x, yy, s_ in zip(d, y, sd):
            right = x > 0.5 * (lo + hi)
            ax.annotate(f"±{s_:.2g}", (x, yy), textcoords="offset points", xytext=(-8, 0) if right else (8, 0),
                        ha="right" if right else "left", va="center", fontsize=7, color="#616161")
        ax.set_yticks(y, [symbols[i] for i in idx], fontsize=9)
        ax.invert_yaxis()
        ax.set_xlabel(f"Δ (estimate − nominal) ± σ ({shown})")
        ax.set_ylabel("parameter")
        ax.grid(True, axis="x", alpha=0.3)
    fig.suptitle(title)
    return fig


def validation_rms_figure(rms_by_solver: dict, title: str, unit: str = "m"):
    """The distribution of validation RMS over Monte Carlo trials, one box per solver."""
    names = list(rms_by_solver)
    f, shown = _display_for(unit, np.concatenate([np.ravel(rms_by_solver[k]) for k in names]) if names else [])
    data = [np.asarray(rms_by_solver[k], dtype=float) * f for k in names]
    fig, ax = _figure(max(6.0, 1.4 * len(names) + 3), 4.5)
    ax = ax[0, 0]
    ax.boxplot(data, showfliers=False)
    rng = np.random.default_rng(0)  # jitter only: the same data give the same picture
    for i, d in enumerate(data, start=1):
        ax.plot(i + rng.uniform(-0.12, 0.12, d.size), d, ".", alpha=0.5, color="#1565c0")
    ax.set_xticks(range(1, len(names) + 1), names)
    ax.set_xlabel("solver")
    ax.set_ylabel(f"validation RMS per trial ({shown})")
    ax.set_title(title)
    ax.grid(True, axis="y", alpha=0.3)
    return fig


def predicted_observed_figure(predicted, observed, title: str, unit: str = "m", labels=None):
    """Predicted against observed accuracy (one point per trial or per solver), with y = x.
    `labels`: one per point, a text or a (group, name) pair such as ("random", "lm")."""
    f, shown = _display_for(unit, np.r_[np.ravel(predicted), np.ravel(observed)])
    p, o = np.asarray(predicted, dtype=float) * f, np.asarray(observed, dtype=float) * f
    fig, ax = _figure(6, 5.5)
    ax = ax[0, 0]
    ax.plot(p, o, "o", color="#1565c0", alpha=0.7)
    top = max(p.max(initial=0.0), o.max(initial=0.0)) * 1.1 or 1.0
    if labels is not None:
        # Points that coincide (solvers reaching the same minimum) share one label, listed once;
        # labels go left of points in the right half so that none leaves the axes.
        spots: dict = {}
        for x, y, t in zip(p, o, labels):
            key = (round(float(x) / top, 3), round(float(y) / top, 3))
            spots.setdefault(key, [x, y, []])[2].append(t)
        for x, y, ts in spots.values():
            right = x > 0.5 * top
            ax.annotate(_joined(ts), (x, y), textcoords="offset points", xytext=(-6, -12) if right else (6, 4),
                        ha="right" if right else "left", fontsize=8)
    ax.plot([0, top], [0, top], "--", color="black", lw=1, label="observed = predicted")
    ax.set_xlim(0, top)
    ax.set_ylim(0, top)
    ax.set_xlabel(f"predicted RMS ({shown})")
    ax.set_ylabel(f"observed RMS ({shown})")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=9)
    return fig


def _joined(labels: list) -> str:
    """The labels of coinciding points: ("random", "lm"), ("random", "gn") -> "random: lm, gn"
    (one group name each, in order); plain texts as they are."""
    groups: dict = {}
    for t in labels:
        head, name = t if isinstance(t, tuple) else (str(t), None)
        groups.setdefault(head, []).extend([] if name is None else [name])
    return "; ".join(f"{h}: {', '.join(names)}" if names else h for h, names in groups.items())


def calibration_figures(cal) -> dict:
    """{file stem: Figure} for a `Calibration`: residuals before and after, Δ ± σ per estimated
    parameter (the method's unknowns, starts rather than nominal values, are left out)."""
    e = cal.experiment
    name = f"{e.model.name} / {e.method.name}, {e.n_poses} poses"
    figs = {"residuals": residuals_figure(cal.before, cal.after, f"Residuals before and after calibration: {name}")}
    est = [p for p in cal.parameters if p.estimated and p.sigma is not None]
    if est:
        figs["parameters"] = parameters_figure([p.parameter.symbol for p in est], [p.delta for p in est],
                                               [p.sigma for p in est], [p.parameter.unit.si for p in est],
                                               f"Estimated parameters, Δ ± σ: {name}")
    return figs


def monte_carlo_figures(mc) -> dict:
    """{file stem: Figure} for a `MonteCarlo`: validation RMS per solver (converged trials) for
    each pose set, and predicted against observed accuracy per (pose set, solver)."""
    figs = {}
    for s in mc.sets:
        rms = {st.solver: st.validation_rms[st.converged] for st in s.solvers}
        figs[f"validation-{s.name}"] = validation_rms_figure(
            rms, f"Validation RMS over {mc.trials} trials: {mc.robot} / {mc.method}, {s.poses} {s.name} poses")
    rows = mc.summary()
    figs["predicted-observed"] = predicted_observed_figure(
        [r["predicted_rms"] for r in rows], [r["after_rms"] for r in rows],
        f"Predicted against observed accuracy: {mc.robot} / {mc.method}",
        labels=[(r["poses"], r["solver"]) for r in rows])
    return figs


__all__ = ["FIGURE_STEMS", "analysis_figures", "calibration_figures", "coverage_figure", "criterion_figure", "monte_carlo_figures",
           "parameters_figure", "png_bytes", "predicted_observed_figure", "rank_sweep_figure", "residuals_figure",
           "save", "selection_figures", "singular_values_figure", "status_figure", "validation_rms_figure",
           "write_figures"]
