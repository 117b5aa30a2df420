"""Tables as text: Markdown through tabulate, CSV through the csv module (which quotes and
doubles inner quotes as RFC 4180 asks)."""
from __future__ import annotations

import csv
import io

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


__all__ = ["csv_text", "markdown_table"]
