"""Plots (kinident/report/plots*.py): every figure has a title, labelled axes with units, shows
the data it is given (in the units it says), and saves to the same PNG bytes for the same
data; `--plots DIR` writes them for analyze and poses and fails cleanly without a folder or
without matplotlib.
"""
from __future__ import annotations

import sys

import numpy as np
import pytest

pytest.importorskip("matplotlib")

import kinident  # noqa: E402
from kinident.cli import main  # noqa: E402
from kinident.report import plots  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"


def labelled(fig) -> list:
    """Every axes that carries data has both labels; the figure (or each axes) has a title."""
    axes = [ax for ax in fig.axes if ax.has_data()]
    assert axes
    for ax in axes:
        assert ax.get_xlabel() and ax.get_ylabel(), (ax.get_xlabel(), ax.get_ylabel())
    assert (fig._suptitle is not None and fig._suptitle.get_text()) or all(ax.get_title() for ax in axes)
    return axes


def png_size(data: bytes) -> tuple[int, int]:
    assert data.startswith(PNG)
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_singular_values_figure_draws_the_tolerance_and_hides_rounding():
    s = np.array([10.0, 3.0, 1.0, 1e-9, 1e-15, 0.0])
    fig = plots.singular_values_figure(s, 1e-8, "σ test", reach=1.2)
    (ax,) = labelled(fig)
    assert ax.get_yscale() == "log" and "1.2 m" in ax.get_ylabel()
    assert any(np.allclose(line.get_ydata(), 1e-8 * 10.0) for line in ax.get_lines())  # the tolerance line
    above, below, noise = [line.get_ydata() for line in ax.get_lines()[:3]]
    np.testing.assert_array_equal(above, [10.0, 3.0, 1.0])
    np.testing.assert_array_equal(below, [1e-9])  # below the tolerance but not rounding: drawn as it is
    np.testing.assert_allclose(noise, [1e-14, 1e-14], rtol=1e-12)  # rounding level: drawn on the floor
    assert png_size(plots.png_bytes(fig)) == (800, 450)


def test_status_figure_shows_each_status_in_table_order():
    statuses = ["identifiable", "combination", "unidentifiable", "identifiable"]
    fig = plots.status_figure(["A0", "D1", "α0", "θ1"], statuses, "t")
    (ax,) = labelled(fig)
    assert [t.get_text() for t in ax.get_yticklabels()] == ["A0", "D1", "α0", "θ1"]
    columns = [t.get_text() for t in ax.get_xticklabels()]
    assert columns == ["○ identifiable", "◎ combination", "× unidentifiable"]  # the statuses present, in order
    (points,) = ax.collections
    xy = points.get_offsets()
    np.testing.assert_array_equal(xy[:, 1], [0, 1, 2, 3])  # one square per parameter, top to bottom
    np.testing.assert_array_equal(xy[:, 0], [0, 1, 2, 0])  # in its status's column: not a rank
    colours = [tuple(np.round(c, 3)) for c in points.get_facecolors()]
    assert colours[0] == colours[3] and len(set(colours)) == 3  # one colour per status


def test_rank_sweep_and_criterion_figures():
    fig = plots.rank_sweep_figure([4, 8, 16], [10, 20, 23], 24, "sweep")
    (ax,) = labelled(fig)
    np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), [10, 20, 23])
    from kinident.design import CriterionCurve

    curve = CriterionCurve("O1", np.array([5, 10]), np.array([0.2, 0.3]), np.array([0.1, 0.2]), np.array([0.05, 0.15]),
                           np.array([0.15, 0.25]), 10, 0.31, 100)
    (ax,) = labelled(plots.criterion_figure(curve, "O1 (dimensionless)", "criterion"))
    lines = {line.get_label(): line for line in ax.get_lines()}
    np.testing.assert_array_equal(lines["greedy selection"].get_ydata(), [0.2, 0.3])
    assert any("0.31" in k for k in lines)


def test_coverage_figure_counts_poses_in_degrees_and_mm():
    rng = np.random.default_rng(0)
    cands = np.column_stack([rng.uniform(-np.pi, np.pi, 500), rng.uniform(0, 0.4, 500)])
    chosen = cands[:20]
    limits = np.array([[-np.pi, np.pi], [0, 0.4]])
    fig = plots.coverage_figure(chosen, cands, ["j1", "slide"], ["R", "P"], limits, "cov")
    axes = labelled(fig)
    assert "°" in axes[0].get_xlabel() and "mm" in axes[1].get_xlabel()
    assert axes[1].get_xlim()[1] == pytest.approx(400, rel=0.1)  # metres shown in mm
    for ax in axes:
        assert ax.get_ylabel() == "poses"
        bars = [p for p in ax.patches if type(p).__name__ == "Rectangle"]
        assert sum(p.get_height() for p in bars) == pytest.approx(20)  # counts of the 20 chosen poses
        (expected,) = [a for a in ax.patches if type(a).__name__ == "StepPatch"]
        assert expected.get_data().values.sum() == pytest.approx(20)  # the candidates scaled to 20 poses


def test_tips_figure_is_a_3d_view_with_equal_axes():
    rng = np.random.default_rng(3)
    cands = rng.uniform([-1, -0.5, 0], [1, 0.5, 0.4], (200, 3))
    fig = plots.tips_figure(cands[:10], cands, "tips")
    (ax,) = fig.axes
    assert ax.name == "3d" and ax.get_title() == "tips"
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x (m)", "y (m)", "z (m)")
    spans = [np.diff(lim)[0] for lim in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
    assert spans == pytest.approx([spans[0]] * 3)  # the same scale on the three axes
    assert len(ax.texts) == 10  # the chosen poses numbered


def test_residuals_figure_on_log_scales_shows_the_after_fit_values():
    rng = np.random.default_rng(1)
    before = rng.normal(0, 1e-3, (50, 3))  # metres
    after = before * 1e-3  # µm-level: invisible on a linear axis beside the mm-level ones
    fig = plots.residuals_figure(before, after, "calibration")
    hist, per_pose = labelled(fig)
    assert hist.get_xscale() == "log" and per_pose.get_yscale() == "log"
    assert "mm" in hist.get_xlabel() and "mm" in per_pose.get_ylabel()
    counts = [p.get_height() for p in hist.patches]
    assert sum(counts) == pytest.approx(100)  # 50 poses before + 50 after
    b, a = per_pose.get_lines()
    np.testing.assert_allclose(b.get_ydata(), np.linalg.norm(before, axis=1) * 1e3)
    np.testing.assert_allclose(a.get_ydata(), np.linalg.norm(after, axis=1) * 1e3)
    lo, hi = per_pose.get_ylim()
    assert lo <= a.get_ydata().min() and hi >= b.get_ydata().max()  # both in view
    assert "RMS" in hist.get_legend().get_texts()[0].get_text()


def test_parameters_figure_in_multiples_of_sigma():
    delta, sigma = [1e-3, 2e-4, -3e-6, 1e-3], [1e-6, 2e-5, 3e-6, 1e-4]  # 1000σ, 10σ, -1σ, 10σ
    fig = plots.parameters_figure(["a1", "alpha1", "d2", "k3"], delta, sigma, ["m", "rad", "m", ""], "Δ/σ")
    (ax,) = labelled(fig)  # one axis: Δ/σ has no unit, so metres and radians can share it
    assert "σ" in ax.get_xlabel() and ax.get_xscale() == "symlog"
    np.testing.assert_allclose(ax.get_lines()[0].get_xdata(), [1000.0, 10.0, -1.0, 10.0])
    texts = [t.get_text() for t in ax.texts]
    assert texts[0] == "+1 ± 0.001 mm" and texts[1].endswith("mrad")  # Δ ± σ in display units
    lo, hi = ax.get_xlim()
    assert lo <= -1000 and hi >= 1000  # the big correction is in view, and so is the small one
    with pytest.raises(ValueError):
        plots.residuals_figure([1.0], [1.0], "bad", unit="inch")


def test_monte_carlo_figure_shares_the_accuracy_axis():
    rng = np.random.default_rng(2)
    rms = {("random", "lm"): rng.uniform(1e-4, 2e-4, 30), ("random", "gn"): rng.uniform(1e-4, 3e-4, 30),
           ("chosen", "lm"): rng.uniform(0.8e-4, 1.5e-4, 30)}
    fig = plots.monte_carlo_figure(rms, [1.5e-4, 1.5e-4, 1.1e-4], [1.6e-4, 1.6e-4, 1.2e-4],
                                   [("random", "lm"), ("random", "gn"), ("chosen", "lm")], "Monte Carlo: x")
    box, acc = labelled(fig)
    assert box.get_shared_y_axes().joined(box, acc)  # one accuracy axis
    assert "µm" in box.get_ylabel() and "predicted" in acc.get_xlabel() and "observed" in acc.get_ylabel()
    assert [t.get_text() for t in box.get_xticklabels()] == ["random: lm", "random: gn", "chosen: lm"]
    # solvers that reach the same minimum are one point with one legend entry
    labels = [t.get_text() for t in acc.get_legend().get_texts()]
    assert labels == ["random: lm, gn", "chosen: lm", "observed = predicted"]
    assert fig._suptitle.get_text() == "Monte Carlo: x"


def test_png_is_deterministic():
    make = lambda: plots.singular_values_figure(np.array([3.0, 2.0, 1e-16]), 1e-8, "same")  # noqa: E731
    assert plots.png_bytes(make()) == plots.png_bytes(make())


# -- the commands ------------------------------------------------------------------------------
def test_analyze_and_poses_write_plots(tmp_path, capsys):
    out = tmp_path / "plots"
    assert main(["analyze", "puma560", "--method", "fixed-point", "--no-profile", "--sweep", "6,12,32",
                 "--plots", str(out)]) == 0
    assert "Rank against the number of poses" in capsys.readouterr().out
    names = sorted(p.name for p in out.iterdir())
    assert names == ["rank-vs-poses.png", "singular-values.png", "status.png"]
    first = (out / "status.png").read_bytes()
    assert main(["analyze", "puma560", "--method", "fixed-point", "--no-profile", "--sweep", "6,12,32",
                 "--plots", str(out)]) == 0
    assert (out / "status.png").read_bytes() == first  # same seed, same bytes
    assert main(["poses", "puma560", "--method", "fixed-point", "--count", "12", "--candidates", "200",
                 "--plots", str(out)]) == 0
    assert {"coverage.png", "criterion.png", "tips.png"} <= {p.name for p in out.iterdir()}
    for p in out.iterdir():
        w, h = png_size(p.read_bytes())
        assert w >= 600 and h >= 400


@pytest.mark.parametrize("args, words", [
    (["--plots", "/nonexistent/deeper/plots"], ["--plots", "parent folder does not exist"]),
    (["--sweep", "4,x"], ["--sweep", "comma-separated"]),
    (["--sweep", "0,4"], ["--sweep", "at least 1"]),
    (["--sweep", "8,64", "--poses", "32"], ["--sweep", "needs at least that many"]),
])
def test_bad_plot_and_sweep_options_exit_2(capsys, args, words):
    assert main(["analyze", "puma560", "--method", "fixed-point", "--no-profile", *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    for w in words:
        assert w in err


def test_plots_folder_that_is_a_file(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["analyze", "puma560", "--method", "pose", "--no-profile", "--plots", str(f)]) == 2
    assert "not a folder" in capsys.readouterr().err


def test_without_matplotlib(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert main(["analyze", "puma560", "--method", "pose", "--no-profile", "--plots", str(tmp_path / "p")]) == 2
    assert "pip install 'kinident[plots]'" in capsys.readouterr().err
    from kinident.report import render

    page = render(kinident.analyze("puma560", "pose", profiles=False), "html")
    assert "The plots need matplotlib" in page and "<img" not in page


def test_sweep_from_the_api_is_nested_and_monotone():
    a = kinident.analyze("puma560", "fixed-point", sweep="3,6,12,24", profiles=False)
    assert a.poses == 24 and list(a.sweep.counts) == [3, 6, 12, 24]
    assert list(a.sweep.ranks) == sorted(a.sweep.ranks) and a.sweep.ranks[-1] == a.rank
