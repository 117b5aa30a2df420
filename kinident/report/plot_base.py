"""What every plot shares: figures (matplotlib, imported only when a figure is made), PNG bytes
without metadata (the same data give the same bytes), the display units and colours."""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np

DPI = 100  # figures are sized in inches for this: 8 in -> 800 px, 10-11 pt text stays legible
STATUS_COLOURS = {"identifiable": "#2e7d32", "weak": "#ef6c00", "combination": "#1565c0",
                  "unidentifiable": "#c62828", "computed": "#757575", "known": "#6a1b9a"}
DISPLAY = {"m": (1e3, "mm"), "rad": (1e3, "mrad"), "": (1e3, "×10⁻³")}  # SI unit -> (factor, shown unit)
BEFORE, AFTER, GREY = "#ef6c00", "#1565c0", "#9e9e9e"
# The file stems each command writes (`--plots DIR` refuses to write over a folder or a file it
# was not asked for before drawing anything, so the names are known up front; the command line
# reads them from here without importing the figures).
FIGURE_STEMS = {"analysis": ("singular-values", "status", "rank-vs-poses"),
                "selection": ("coverage", "criterion", "tips"),
                "calibration": ("residuals", "parameters"), "monte_carlo": ("monte-carlo",)}


def figure(width: float, height: float, rows: int = 1, cols: int = 1, **kw):
    """A Figure (constrained layout) and its axes as a 2-D array."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False, **kw)
    return fig, axes


def save(fig, path) -> Path:
    """Write `fig` as a PNG (deterministic: no software or date metadata), atomically and
    never over a folder (`kinident.io.write_bytes`)."""
    from ..io import write_bytes

    write_bytes(png_bytes(fig), str(path), "path")
    return Path(path)


def png_bytes(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


def write_figures(figures: dict, folder, prefix: str = "") -> list[Path]:
    """Save {stem: Figure} as PNGs in `folder` (`prefix` + stem + .png); the paths written."""
    folder = Path(folder)
    return [save(fig, folder / f"{prefix}{stem}.png") for stem, fig in figures.items()]


def display(unit: str) -> tuple[float, str]:
    """(factor, shown unit) for an SI unit: mm, mrad, ×10⁻³."""
    if unit not in DISPLAY:
        raise ValueError(f"unit must be one of {', '.join(repr(u) for u in DISPLAY)}, got {unit!r}")
    return DISPLAY[unit]


def display_for(unit: str, values) -> tuple[float, str]:
    """`display`, but micrometres for lengths all below 1 mm (calibrated accuracies are tens of
    µm: 0.016 mm on an axis reads worse than 16 µm)."""
    v = np.abs(np.asarray(values, dtype=float))
    v = v[np.isfinite(v)]
    if unit == "m" and v.size and v.max() < 1e-3:
        return 1e6, "µm"
    return display(unit)


__all__ = ["AFTER", "BEFORE", "DISPLAY", "DPI", "FIGURE_STEMS", "GREY", "STATUS_COLOURS", "display", "display_for", "figure",
           "png_bytes", "save", "write_figures"]
