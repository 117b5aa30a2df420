"""The figures of `identify analyze` and `identify poses` (matplotlib, imported only when a
figure is made).

- analyze: `singular_values_figure` (log scale, the rank tolerance drawn), `status_figure` (each
  parameter's status, in table order), `rank_sweep_figure` (rank against the number of poses).
- poses: `coverage_figure` (per joint, how many chosen poses fall in each range, against what a
  random set would give), `criterion_figure` (the criterion against the count, with the
  random-pose baseline), `tips_figure` (a 3-D view of the chosen tip positions in the cell).
"""
from __future__ import annotations

import math

import numpy as np

from ..analysis import Status
from .plot_base import AFTER, GREY, STATUS_COLOURS, figure

ROUNDING = 1e-13  # of σ_max: below this a singular value is rounding (√M·eps ~ 1e-14 for 10⁴ rows)


def singular_values_figure(sigma, rtol: float, title: str, reach: float | None = None):
    """Scaled singular values on a log scale, the rank tolerance rtol·σ_max as a line. Values at
    rounding level (below ROUNDING·σ_max, or 0) are drawn on the floor line 1e-15·σ_max: their
    digits depend on the BLAS build, so the picture does not show them."""
    s = np.sort(np.asarray(sigma, dtype=float))[::-1]
    fig, ax = figure(8, 4.5)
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


def status_figure(symbols, statuses, title: str):
    """One row per parameter in table order (top to bottom), one column per status: a square in
    the column of the parameter's status, in its colour, with its mark. The rank is the table's
    and the singular values' business; this shows which parameter is which."""
    n = len(symbols)
    order = [s for s in STATUS_COLOURS if s in set(statuses)]
    fig, ax = figure(max(6.0, 2.0 + 1.45 * len(order)), 1.5 + 0.26 * n)
    ax = ax[0, 0]
    x = np.array([order.index(s) for s in statuses], dtype=float)
    y = np.arange(n)
    ax.scatter(x, y, marker="s", s=150, c=[STATUS_COLOURS[s] for s in statuses], zorder=3)
    for xi, yi, s in zip(x, y, statuses):
        ax.text(xi + 0.18, yi, Status(s).mark, va="center", fontsize=10, color=STATUS_COLOURS[s])
    ax.set_yticks(y, list(symbols), fontsize=9)
    ax.set_xticks(range(len(order)), [f"{Status(s).mark} {s}" for s in order], fontsize=9)
    ax.set_xlim(-0.6, len(order) - 0.4)
    ax.set_ylim(n - 0.4, -0.6)  # table order, top to bottom
    ax.set_xlabel("status (docs/analysis.md)")
    ax.set_ylabel("parameter (table order)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    return fig


def rank_sweep_figure(counts, ranks, unknowns: int, title: str):
    fig, ax = figure(8, 4.5)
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
    """Per joint: how many chosen poses fall in each range (bars), against how many a random set
    of as many candidates would put there (the candidates' counts scaled by m/N, a grey line);
    revolute joints in degrees, prismatic in mm. Bins: 2·√m (6 to 24), so that the bars are not
    all ones."""
    chosen, candidates = np.atleast_2d(chosen), np.atleast_2d(candidates)
    m, N = chosen.shape[0], candidates.shape[0]
    bins = bins or int(np.clip(round(2 * math.sqrt(m)), 6, 24))
    n = len(names)
    cols = min(3, n)
    rows = math.ceil(n / cols)
    fig, axes = figure(3.2 * cols, 2.6 * rows + 0.7, rows, cols)
    for i in range(rows * cols):
        ax = axes[i // cols, i % cols]
        if i >= n:
            ax.set_axis_off()
            continue
        f, unit = (180.0 / math.pi, "°") if kinds[i] == "R" else (1e3, "mm")
        lo, hi = limits[i] * f
        edges = np.linspace(lo, hi, bins + 1)
        ax.hist(chosen[:, i] * f, bins=edges, color=AFTER, alpha=0.8, label=f"chosen ({m})")
        expected, _ = np.histogram(candidates[:, i] * f, bins=edges)
        ax.stairs(expected * (m / N), edges, color="#424242", lw=1.5, label=f"a random set of {m} (candidates × m/N)")
        ax.set_title(names[i], fontsize=10)
        ax.set_xlabel(f"joint value ({unit})", fontsize=9)
        ax.set_ylabel("poses", fontsize=9)
        ax.tick_params(labelsize=8)
    fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="outside lower center", ncols=2, fontsize=9)
    fig.suptitle(title)
    return fig


def criterion_figure(curve, label: str, title: str):
    """`curve`: a `design.CriterionCurve` (counts, greedy, random median and band, chosen)."""
    fig, ax = figure(8, 4.5)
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


def tips_figure(chosen, candidates, title: str, base=(0.0, 0.0, 0.0)):
    """A 3-D view of the measured points (m): the candidates' (small, grey), the chosen poses'
    (large, numbered in the poses file's order) and the robot's base frame origin; equal scales
    on the three axes, so that the cell is not distorted."""
    chosen, candidates = np.atleast_2d(chosen), np.atleast_2d(candidates)
    fig, axes = figure(7.5, 6.5, subplot_kw={"projection": "3d"})
    ax = axes[0, 0]
    ax.scatter(*candidates.T, s=4, color=GREY, alpha=0.6, label=f"candidates ({len(candidates)})")
    ax.scatter(*chosen.T, s=28, color=AFTER, depthshade=False, label=f"chosen ({len(chosen)})")
    for k, p in enumerate(chosen, start=1):
        ax.text(*p, f" {k}", fontsize=7, color=AFTER)
    ax.scatter(*np.asarray(base, dtype=float), marker="^", s=80, color="black", label="robot base frame")
    pts = np.vstack([candidates, chosen, np.asarray(base, dtype=float)[None]])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    mid, half = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-3)
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=9)
    return fig


# -- the figures of a result ------------------------------------------------------------------
def _short(name: str, limit: int = 30) -> str:
    """A robot's name for a title: a long file name cut, so that the title fits the figure."""
    return name if len(name) <= limit else name[: limit - 1] + "…"


def analysis_figures(a, sweep=None) -> dict:
    """{file stem: Figure} for an `Analysis` (and a `RankSweep`, if any)."""
    e = a.experiment
    name = f"{_short(a.robot)} / {a.method}, {a.poses} poses"
    reach = e.model.reach if e is not None else None
    n = sum(p.status not in (Status.KNOWN, Status.COMPUTED) for p in a.parameters)
    figs = {"singular-values": singular_values_figure(a.singular_values, a.rank_tolerance,
                                                      f"Singular values: {name} (rank {a.rank} of {n})", reach),
            "status": status_figure([p.symbol for p in a.parameters], [p.status.value for p in a.parameters],
                                    f"Status per parameter: {name}")}
    if sweep is not None:
        figs["rank-vs-poses"] = rank_sweep_figure(sweep.counts, sweep.ranks, sweep.unknowns,
                                                  f"Rank against the number of poses: {_short(a.robot)} / {a.method}")
    return figs


def selection_figures(sel, curve=None) -> dict:
    """{file stem: Figure} for a `Selection` (and its `CriterionCurve`, if any)."""
    from ..kinematics import tool_pose

    chosen, cands = sel.experiment, sel.candidates
    joints = chosen.model.joints
    sensed = [i for i, j in enumerate(joints) if not j.passive]
    names = [joints[i].name or f"q{i + 1}" for i in sensed]
    limits = chosen.model.limits[sensed]
    robot = f"{_short(chosen.model.name)} / {chosen.method.name}"
    kinds = [joints[i].type for i in sensed]
    figs = {"coverage": coverage_figure(chosen.Q[:, sensed], cands.Q[:, sensed], names, kinds, limits,
                                        f"Joint coverage: {sel.count} chosen poses ({robot})")}
    if curve is not None:
        from ..design import SOURCES  # here: analyze and calibrate need not load the pose selection

        label = f"{curve.criterion} (scaled, dimensionless)\n{SOURCES[curve.criterion].split(':')[0]}"
        figs["criterion"] = criterion_figure(curve, label, f"{curve.criterion} against the number of poses: {robot}")
    tip = lambda e: tool_pose(e.model, e.Q, e.model.values, e.rod)[0]  # noqa: E731  (the measured point)
    figs["tips"] = tips_figure(tip(chosen), tip(cands), f"Measured points of the chosen poses: {robot}",
                               base=chosen.model.base_xyz)
    return figs


__all__ = ["analysis_figures", "coverage_figure", "criterion_figure", "rank_sweep_figure", "selection_figures",
           "singular_values_figure", "status_figure", "tips_figure"]
