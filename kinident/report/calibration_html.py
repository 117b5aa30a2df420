"""The calibration report as one self-contained HTML page (`identify calibrate --format html`):
the summary, the parameter table, the correlations, the residual structure, the notes and
warnings, the per-pose residuals (summarised unless `per_pose`) and the plots inlined as PNG
data URIs, the same content as the Markdown report (calibration_report.py)."""
from __future__ import annotations

import html
import re

from ..estimation.calibrate import Calibration
from .calibration_report import (LEGEND, STRUCTURE_HEAD, STRUCTURE_TEXT, correlations_text, headline, histogram,
                                 parameter_table, per_pose_rows, structure_rows, summary_items)
from .html import figures_html, messages_html, page, table_html
from .plots import calibration_figures

CAPTIONS = {"residuals": "Residual per pose before and after the fit, on log scales: their distribution and "
                         "their value per pose.",
            "parameters": "Each estimated correction in multiples of its standard deviation σ (linear within "
                          "±3σ, logarithmic beyond), with Δ ± σ in display units at the right."}


def _inline(text: str) -> str:
    """Escaped text with Markdown's **bold** as <strong>."""
    return re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", html.escape(text, quote=True))


def calibration_html(cal: Calibration, per_pose: bool = False) -> str:
    d = cal.to_dict()
    title = f"Calibration of {d['robot']}: {d['method']}"
    body = [f"<h1>{html.escape(title)}</h1>", f"<p>{_inline(headline(d))}</p>", "<ul>",
            *(f"<li>{_inline(item)}</li>" for item in summary_items(d)), "</ul>"]
    units, head, rows = parameter_table(cal, d)
    head = [h or "Status" for h in head]
    body += ["<h2>Parameters</h2>", f"<p>{html.escape(units)}</p>", table_html(head, rows, numeric={2, 3, 4}),
             f'<p class="legend">{html.escape(LEGEND)}</p>']
    if d["correlations"]:
        body.append(f"<p>{html.escape(correlations_text(d))}</p>")
    if d["structure"]:
        body += ["<h2>Residual structure after the fit</h2>", f"<p>{html.escape(STRUCTURE_TEXT)}</p>",
                 table_html(STRUCTURE_HEAD, structure_rows(d))]
    body += messages_html(d["warnings"], d["notes"])
    what, phead, prows = per_pose_rows(d, per_pose)
    body += ["<h2>Per-pose residuals</h2>", f"<p>Length rows, per pose (µm): {html.escape(what)}; rows as in the "
             "data file.</p>", table_html([h or "Note" for h in phead], prows, numeric=set(range(len(phead) - 1)))]
    if len(prows) < len(d["per_pose"]):
        hist = histogram([p["after"] * 1e6 for p in d["per_pose"]])
        body += ["<p>Residual per pose after the fit, all poses:</p>",
                 table_html(["After (µm)", "Poses"], [[f"{lo:.3g} – {hi:.3g}", c] for lo, hi, c in hist],
                            numeric={1})]
    body.append("<h2>Plots</h2>")
    body += figures_html(lambda: {k: (f, CAPTIONS[k]) for k, f in calibration_figures(cal).items()})
    return page(title, body)


__all__ = ["calibration_html"]
