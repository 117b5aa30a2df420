"""Plots (kinident/report/plots.py): every figure has a title, labelled axes with units, shows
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


def test_status_figure_bars_are_the_ranks_in_table_order():
    fig = plots.status_figure(["A0", "D1", "α0"], ["identifiable", "combination", "unidentifiable"], [1, 1, 1], "t")
    (ax,) = labelled(fig)
    bars = ax.patches
    assert [b.get_width() for b in bars] == [1, 1, 1]
    assert [t.get_text() for t in ax.get_yticklabels()] == ["A0", "D1", "α0"]
    colours = {tuple(np.round(b.get_facecolor(), 3)) for b in bars}
    assert len(colours) == 3  # one colour per status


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


def test_coverage_figure_in_degrees_and_mm():
    rng = np.random.default_rng(0)
    cands = np.column_stack([rng.uniform(-np.pi, np.pi, 500), rng.uniform(0, 0.4, 500)])
    chosen = cands[:20]
    limits = np.array([[-np.pi, np.pi], [0, 0.4]])
    fig = plots.coverage_figure(chosen, cands, ["j1", "slide"], ["R", "P"], limits, "cov")
    axes = labelled(fig)
    assert "°" in axes[0].get_xlabel() and "mm" in axes[1].get_xlabel()
    assert axes[1].get_xlim()[1] == pytest.approx(400, rel=0.1)  # metres shown in mm


def test_residuals_figure_from_synthetic_residuals():
    rng = np.random.default_rng(1)
    before = rng.normal(0, 1e-3, (50, 3))  # metres
    after = before * 0.1
    fig = plots.residuals_figure(before, after, "calibration")
    hist, per_pose = labelled(fig)
    assert "mm" in hist.get_xlabel() and "mm" in per_pose.get_ylabel()
    counts = [p.get_height() for p in hist.patches]
    assert sum(counts) == pytest.approx(100)  # 50 poses before + 50 after
    b, a = per_pose.get_lines()
    np.testing.assert_allclose(b.get_ydata(), np.linalg.norm(before, axis=1) * 1e3)
    np.testing.assert_allclose(a.get_ydata(), np.linalg.norm(after, axis=1) * 1e3)
    assert "RMS" in hist.get_legend().get_texts()[0].get_text()


def test_parameters_figure_keeps_units_apart():
    fig = plots.parameters_figure(["a1", "alpha1", "d2", "k3"], [1e-4, 2e-4, -3e-4, 1e-3], [1e-5, 2e-5, 3e-5, 1e-4],
                                  ["m", "rad", "m", ""], "Δ ± σ")
    axes = labelled(fig)
    assert len(axes) == 3  # metres, radians and gains never share an axis
    assert "mm" in axes[0].get_xlabel() and "mrad" in axes[1].get_xlabel()
    lengths = axes[0].get_lines()[0].get_xdata()
    np.testing.assert_allclose(lengths, [0.1, -0.3])  # mm
    with pytest.raises(ValueError):
        plots.residuals_figure([1.0], [1.0], "bad", unit="inch")


def test_monte_carlo_figures():
    rng = np.random.default_rng(2)
    rms = {"lm": rng.uniform(1e-4, 2e-4, 30), "sr-inverse": rng.uniform(1e-4, 3e-4, 30)}
    (ax,) = labelled(plots.validation_rms_figure(rms, "validation"))
    # accuracies below 1 mm are shown in µm (0.1-0.3 mm -> 100-300 µm)
    assert [t.get_text() for t in ax.get_xticklabels()] == ["lm", "sr-inverse"] and "µm" in ax.get_ylabel()
    (ax,) = labelled(plots.predicted_observed_figure([1e-4, 2e-4], [1.1e-4, 2.5e-4], "accuracy", labels=["lm", "sr"]))
    np.testing.assert_allclose(ax.get_lines()[0].get_xdata(), [100.0, 200.0])
    assert "predicted" in ax.get_xlabel() and "observed" in ax.get_ylabel()
    (ax,) = labelled(plots.predicted_observed_figure([2e-3], [3e-3], "accuracy", labels=[("random", "lm")]))
    assert "mm" in ax.get_xlabel()
    # solvers that reach the same minimum share one label, not four labels drawn over each other
    (ax,) = labelled(plots.predicted_observed_figure([1e-5] * 3, [1.2e-5] * 3, "same",
                                                     labels=[("random", "lm"), ("random", "gn"), ("chosen", "lm")]))
    assert [t.get_text() for t in ax.texts] == ["random: lm, gn; chosen: lm"]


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
    assert {"coverage.png", "criterion.png"} <= {p.name for p in out.iterdir()}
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
