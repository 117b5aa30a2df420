"""Tables as text: Markdown through tabulate, CSV through the csv module (which quotes and
doubles inner quotes as RFC 4180 asks)."""
from __future__ import annotations

import csv
import io
import json
import math

from tabulate import tabulate


def markdown_table(headers, rows) -> str:
    """A GitHub-flavoured Markdown table. Cells are shown as given (no number re-formatting);
    a '|' inside a cell is escaped so that it cannot split the row."""
    clean = [[_cell(c) for c in row] for row in rows]
    return tabulate(clean, headers=list(headers), tablefmt="github", disable_numparse=True)


def _cell(value) -> str:
    text = "" if value is None else str(value)
    return text.replace("|", "\\|").replace("\n", " ")


def csv_text(headers, rows) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(list(headers))
    for row in rows:
        w.writerow(["" if c is None else c for c in row])
    return buf.getvalue()


def json_text(doc) -> str:
    """A document as indented UTF-8 JSON text; NaN and infinities become null (JSON has no such
    numbers, and `json.dumps` would write the invalid `NaN`)."""
    return json.dumps(_finite(doc), indent=2, ensure_ascii=False) + "\n"


def _finite(value):
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


__all__ = ["csv_text", "json_text", "markdown_table"]
