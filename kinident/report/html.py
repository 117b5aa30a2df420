"""One self-contained HTML page per result (`--format html`): the table, the causes and
remedies, the warnings and notes, and the plots inlined as PNG data URIs. No script, font,
style sheet or image is fetched: the page opens without network access. Without matplotlib
the page says so in place of the plots.
"""
from __future__ import annotations

import base64
import html
import math

from ..analysis import Analysis, Cause, Status
from ..analysis.rank import RTOL
from ..analysis.wording import estimated_text
from ..design import CRITERIA, SOURCES, Selection, criterion_curve
from .analysis_report import note_text, status_text
from .selection_report import accuracy_parts, accuracy_rows, accuracy_where, chosen_line, context_lines, pose_rows
from .plots import analysis_figures, png_bytes, selection_figures

STYLE = """
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 2em auto; max-width: 1100px; color: #212121;
       line-height: 1.4; padding: 0 1em; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; } h2 { font-size: 1.25em; margin-top: 1.6em; }
h3 { font-size: 1.02em; margin: 1em 0 0.3em; } li { margin: 0.15em 0; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.92em; }
th, td { border: 1px solid #bdbdbd; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #eeeeee; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.col-status, td.col-parameter, td.col-cause, td.col-index { white-space: nowrap; }
tr.identifiable td.col-status { color: #2e7d32; } tr.weak td.col-status { color: #ef6c00; }
tr.combination td.col-status { color: #1565c0; } tr.unidentifiable td.col-status { color: #c62828; }
tr.known td.col-status, tr.computed td.col-status { color: #6a1b9a; }
.warning { background: #fff3e0; border-left: 4px solid #ef6c00; padding: 0.4em 0.8em; margin: 0.4em 0; }
.note { background: #f5f5f5; border-left: 4px solid #9e9e9e; padding: 0.4em 0.8em; margin: 0.4em 0; }
figure { margin: 1em 0; } figure img { max-width: 100%; height: auto; border: 1px solid #e0e0e0; }
figcaption { font-size: 0.9em; color: #616161; } .legend { font-size: 0.9em; color: #424242; }
"""


def _e(text) -> str:
    return html.escape("" if text is None else str(text), quote=True)


def page(title: str, body: list[str]) -> str:
    return "\n".join(["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
                      '<meta name="viewport" content="width=device-width, initial-scale=1">',
                      f"<title>{_e(title)}</title>", f"<style>{STYLE}</style>", "</head>", "<body>", *body,
                      "</body>", "</html>"]) + "\n"


def table_html(headers, rows, classes=None, numeric=()) -> str:
    out = ["<table>", "<thead><tr>" + "".join(f"<th>{_e(h)}</th>" for h in headers) + "</tr></thead>", "<tbody>"]
    for k, row in enumerate(rows):
        cls = f' class="{_e(classes[k])}"' if classes else ""
        cells = "".join(f'<td class="{"num" if c in numeric else "col-" + headers[c].split()[0].lower()}">{_e(v)}</td>'
                        for c, v in enumerate(row))
        out.append(f"<tr{cls}>{cells}</tr>")
    return "\n".join(out + ["</tbody>", "</table>"])


def figures_html(make) -> list[str]:
    """<figure> elements for {stem: (Figure, caption)} from `make()`, or a note without matplotlib."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return ['<p class="note">The plots need matplotlib (pip install \'kinident[plots]\').</p>']
    out = []
    for stem, (fig, caption) in make().items():
        data = base64.b64encode(png_bytes(fig)).decode("ascii")
        out.append(f'<figure id="plot-{_e(stem)}"><img alt="{_e(caption)}" src="data:image/png;base64,{data}">'
                   f"<figcaption>{_e(caption)}</figcaption></figure>")
    return out


def messages_html(warnings, notes) -> list[str]:
    out = []
    if warnings:
        out += ["<h2>Warnings</h2>"] + [f'<p class="warning">{_e(w)}</p>' for w in warnings]
    if notes:
        out += ["<h2>Notes</h2>"] + [f'<p class="note">{_e(n)}</p>' for n in notes]
    return out


# -- analysis ---------------------------------------------------------------------------------
CAPTIONS = {
    "singular-values": "Singular values of the scaled identification Jacobian; those below the dashed rank "
                       "tolerance are dependent directions.",
    "status": "Status per parameter in table order: a square in the column of its status.",
    "rank-vs-poses": "First-order rank of the first k poses, against k.",
}


def analysis_html(a: Analysis) -> str:
    e = a.experiment
    title = f"{a.robot}: {a.method}"
    n_free = sum(p.status not in (Status.KNOWN, Status.COMPUTED) for p in a.parameters)
    body = [f"<h1>{_e(title)}</h1>"]
    if e is not None:
        unknowns = f" + {len(e.unknowns)} of the method" if e.unknowns else ""
        known = f"; {len(e.known)} known" if e.known else ""
        body.append(f"<p>Measures: {_e(e.method.measures)}. Poses: {a.poses}. Unknowns: {len(e.free)} robot "
                    f"parameters{_e(unknowns)}{_e(known)}.</p>")
        if e.settings.get("tip"):
            body.append(f"<p>Tip: {_e(e.settings['tip'])}.</p>")
        joints = [j.name for j in e.model.joints if j.name]
        if joints:
            body.append("<p>Joints: " + _e(", ".join(f"{i} = {nm}" for i, nm in enumerate(joints, start=1))) + ".</p>")
    cond = f"{a.condition_number:.4g}" if math.isfinite(a.condition_number) else "∞"
    counts: dict[str, int] = {}
    for p in a.parameters:
        counts[p.mark] = counts.get(p.mark, 0) + 1
    marks = ", ".join(f"{s.mark} {counts[s.mark]}" for s in Status if s.mark in counts)
    body.append(f"<p><strong>Rank {a.rank} of {n_free}</strong> (first order; σ counts if σ &gt; {RTOL:g}·σ_max). "
                f"Condition number {cond}. Marks: {_e(marks)}.</p>")
    body.append("<h2>Parameters</h2>")
    rows = [[p.symbol, status_text(p), p.rank, p.relation.symbols if p.relation else "",
             p.cause.value if p.cause else "", note_text(p)] for p in a.parameters]
    headers = ["Parameter", "Status", "Rank", "Relation", "Cause", "Note"]
    if a.estimated is not None and e is not None:  # question 2: the estimated set (docs/analysis.md)
        headers.insert(3, "Estimated")
        for row, p in zip(rows, a.parameters):
            row.insert(3, estimated_text(e, p))
    body.append(table_html(headers, rows, [p.status.value for p in a.parameters], numeric={2}))
    body.append('<p class="legend">○ identifiable · ● weak (first-order dependent, not exactly) · '
                "◎ combination · × unidentifiable · # computed · = known. Estimated: in the set a calibration "
                "estimates, checked for finite moves (docs/analysis.md).</p>")
    body += _causes(a)
    body += messages_html(a.warnings, a.notes)
    body.append("<h2>Plots</h2>")
    body += figures_html(lambda: _analysis_plots(a))
    if e is not None:
        body.append(f'<p class="legend">Scaling: lengths in units of the reach L = {e.model.reach:.4g} m, angles in '
                    "radians (docs/analysis.md).</p>")
    return page(title, body)


def _analysis_plots(a: Analysis) -> dict:
    return {k: (f, CAPTIONS[k]) for k, f in analysis_figures(a, a.sweep).items()}


CAUSES = {  # what each cause means, in a line (docs/analysis.md has the detectors)
    Cause.LINEAR_ENTRY: "the lengths enter linearly, so the whole geometry can be scaled",
    Cause.PARALLEL_AXIS: "translations along consecutive parallel joint axes cannot be told apart",
    Cause.FOUR_BAR: "links of a parallelogram loop stay parallel in every pose",
    Cause.IMMOBILITY: "a joint next to it does not move in these poses",
    Cause.EXCITATION: "these poses do not excite it, well-spread poses would",
    Cause.NO_EFFECT: "it has no effect on the measurement",
    Cause.SECOND_ORDER: "dependent at first order only: it converges, but is poorly determined",
    Cause.REDUNDANT: "the same motion is described twice by the parameters",
}


def _causes(a: Analysis) -> list[str]:
    """The causes found, in the order of `Cause`, each with its parameters and their notes
    (the relation and the remedy)."""
    groups: dict[Cause, list] = {}
    for p in a.parameters:
        row = p.if_free if p.status is Status.KNOWN else p
        if row is not None and row.cause is not None:
            known = " (known; were it unknown)" if p.status is Status.KNOWN else ""
            groups.setdefault(row.cause, []).append(f"<li><strong>{_e(p.symbol)}</strong>{known}: {_e(row.note)}</li>")
    out = ["<h2>Causes and remedies</h2>"] if groups else []
    for cause in Cause:
        if cause in groups:
            out += [f"<h3>{_e(cause.value)}: {_e(CAUSES.get(cause, ''))}</h3>", "<ul>", *groups[cause], "</ul>"]
    return out


# -- pose selection ---------------------------------------------------------------------------
def selection_html(sel: Selection) -> str:
    """The selection report as a page: the settings, the identifiable set, the observability
    indices against random sets, the continuous bound, the predicted accuracy (with --noise),
    the chosen poses and the plots."""
    d = sel.to_dict()
    title = f"Poses for {d['model']}, method {d['method']}"
    symbols = {p.name: p.symbol for p in sel.experiment.model.parameters}
    base = ", ".join(symbols.get(n, n) for n in d["base_parameters"])
    proved = " (the minimum)" if d["min_poses"] == d["min_poses_lower_bound"] else \
        f" (greedy; no fewer than {d['min_poses_lower_bound']} can)"
    body = [f"<h1>{_e(title)}</h1>", "<h2>Settings</h2>", "<ul>",
            f"<li>candidates: {_e(d['candidates'])}</li>"]
    if d["settings"]:
        body.append("<li>method settings: " + _e("; ".join(f"{k} {_setting(v)}" for k, v in d["settings"].items()))
                    + " (SI: m, rad)</li>")
    body += [f"<li>{_e(chosen_line(d))}</li>",
             f"<li>the identifiable set: {len(d['base_parameters'])} parameters ({_e(base)})</li>",
             f"<li>rank of the chosen poses on it: {d['rank']} of {len(d['base_parameters'])}</li>",
             f"<li>smallest number of poses for full rank: {d['min_poses']}{_e(proved)}</li>",
             *(f"<li>{_e(line)}</li>" for line in context_lines(sel)), "</ul>",
             "<h2>Observability indices</h2>",
             table_html(["Index", "Chosen", f"Median of {d['random_sets']} random sets", "Best random", "What it measures"],
                    [[k, _fmt(d["indices"][k]), _fmt(d["random_median"][k]), _fmt(d["random_best"][k]), SOURCES[k]]
                     for k in CRITERIA], numeric={1, 2, 3}),
             "<h2>The bound</h2>",
             f"<p>Continuous bound (D-optimal weights on the candidates, Titterington's multiplicative algorithm): "
             f"log det M* = {_fmt(d['continuous_logdet'])}, O1 ≤ {_fmt(d['continuous_O1'])} for any number of "
             f"poses. D-efficiency of the chosen poses: <strong>{_fmt(d['d_efficiency'])}</strong> (at least "
             f"{_fmt(d['d_efficiency_certified'])} with the bound's remaining gap).</p>"]
    acc = d.get("predicted_accuracy")
    if acc is not None:
        body += ["<h2>Predicted accuracy after calibration</h2>",
                 f"<p>{_e(accuracy_where(acc)[0].upper() + accuracy_where(acc)[1:])} (docs/calibration.md).</p>",
                 table_html(["Poses", "RMS (µm)", "95th percentile (µm)"], accuracy_rows(acc), numeric={1, 2}),
                 f"<p>{_e(accuracy_parts(acc))}</p>"]
    body += messages_html(d["warnings"], d["notes"])
    head, rows = pose_rows(sel)
    body += ["<h2>The chosen poses</h2>",
             "<p>" + (f"Written as a poses file: {_e(sel.poses_file)}. " if sel.poses_file else "")
             + "Joint values in degrees (metres for prismatic joints); the poses file is SI.</p>",
             table_html(head, rows, numeric=set(range(len(head))))]
    body.append("<h2>Plots</h2>")
    body += figures_html(lambda: _selection_plots(sel))
    return page(title, body)


def _setting(v) -> str:
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(_setting(x) for x in v) + ")"
    return _fmt(v) if isinstance(v, float) else str(v)


def _selection_plots(sel: Selection) -> dict:
    captions = {"coverage": "How many chosen poses fall in each range of every joint, against what a random set of "
                            "as many candidates would give.",
                "criterion": "The criterion against the number of poses: greedy selection against random sets.",
                "tips": "The measured points of the chosen poses (numbered as in the poses file) and of the "
                        "candidates, in the robot's base frame."}
    curve = criterion_curve(sel, seed=sel.seed) if sel.candidates is not None else None
    figs = selection_figures(sel, curve) if sel.candidates is not None else {}
    return {k: (f, captions[k]) for k, f in figs.items()}


def _fmt(v) -> str:
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.6g}"


__all__ = ["analysis_html", "figures_html", "messages_html", "page", "selection_html", "table_html"]
