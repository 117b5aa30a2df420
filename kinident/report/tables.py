"""Tables as text: GitHub-flavoured Markdown through tabulate, CSV through the csv module
(which quotes and doubles inner quotes as RFC 4180 asks).

Markdown is read in a terminal as often as rendered, so it fits WIDTH columns: `fitted_table`
moves the longest cells of its note columns under the table as numbered notes ([1] in the cell)
until the table fits, and `wrap_markdown` wraps every other long line (paragraphs, list items)
at spaces, which Markdown reads as the same paragraph. Widths are counted in the text's ASCII
spelling (`--ascii`: α0 -> alpha0), so that both fit. What cannot break stays long: a table
whose fixed columns are wider, a word (a URL) longer than the width.
"""
from __future__ import annotations

import csv
import io
import json
import math
import re

import tabulate as _tabulate

from ..io import to_ascii

WIDTH = 100  # columns of a terminal; Markdown reports fit it


def width(text: str) -> int:
    """Columns a line takes in the wider of its two spellings (Unicode, or ASCII for --ascii)."""
    return max(len(text), len(to_ascii(text)))


def markdown_table(headers, rows) -> str:
    """A GitHub-flavoured Markdown table. Cells are shown as given (no number re-formatting);
    a '|' inside a cell is escaped so that it cannot split the row."""
    head = [_cell(h) for h in headers]
    clean = [[_cell(c) for c in row] + [""] * (len(head) - len(row)) for row in rows]
    # tabulate pads every header by MIN_PADDING (2) spaces; a report must fit WIDTH columns, so
    # columns are as wide as their widest cell, the padding switched off for this call only.
    saved, _tabulate.MIN_PADDING = _tabulate.MIN_PADDING, 0
    try:
        return _tabulate.tabulate(clean, headers=head, tablefmt="github", disable_numparse=True)
    finally:
        _tabulate.MIN_PADDING = saved


def fitted_table(headers, rows, movable=(), limit: int = WIDTH, keep=None) -> str:
    """A Markdown table of at most `limit` columns where its `movable` columns (indices) allow:
    their longest cells, longest first, become references [k] to numbered notes listed under the
    table (the same text once). `keep(col, text)` may give a short text to leave in front of the
    reference ("not even alone [2]"). The notes are a list, wrapped to `limit`."""
    rows = [["" if c is None else str(c) for c in row] for row in rows]
    moved: dict = {}  # (row, column) -> the cell's text, now a note
    while True:
        table = _numbered(headers, rows, moved, keep)
        if max(len(line) for t in (table, to_ascii(table)) for line in t.splitlines()) <= limit:
            break
        cells = [(len(r[c]), k, c) for k, r in enumerate(rows) for c in movable if (k, c) not in moved and len(r[c]) > 4]
        if not cells:
            break
        longest = max(n for n, _, _ in cells)
        moved.update({(k, c): rows[k][c] for n, k, c in cells if n == longest})
    notes = _order(rows, moved)
    if not notes:
        return table
    listed = [_wrapped(f"- [{k}] {t}", limit, "  ") for k, t in enumerate(notes, start=1)]
    return table + "\n\n" + "\n".join(listed)


def _order(rows, moved: dict) -> list[str]:
    """The moved texts in reading order (rows, then columns), each once: note k is the k-th."""
    out: list[str] = []
    for key in sorted(moved):
        if moved[key] not in out:
            out.append(moved[key])
    return out


def _numbered(headers, rows, moved: dict, keep) -> str:
    notes = _order(rows, moved)
    shown = [list(r) for r in rows]
    for (k, c), text in moved.items():
        head = keep(c, text) if keep else ""
        shown[k][c] = (f"{head} " if head else "") + f"[{notes.index(text) + 1}]"
    return markdown_table(headers, shown)


def _wrapped(line: str, limit: int, indent: str) -> str:
    """`line` broken at spaces into lines of at most `limit` (a longer word stays whole), the
    continuation lines indented by `indent`. No continuation line starts with what Markdown
    would read as the start of a list, a heading or a quote ("- ", "+ ", "1. ", "# ", "> "):
    such a word stays with the word before it."""
    lead = line[: len(line) - len(line.lstrip(" "))]
    units: list[str] = []
    for word in line[len(lead):].split(" "):
        if not word:
            continue
        if units and (word in ("-", "+", "*", ">", "=") or not word.strip("#") or re.fullmatch(r"\d+[.)]", word)):
            units[-1] += " " + word
        else:
            units.append(word)
    if not units:
        return line
    out, cur = [], lead + units[0]
    for u in units[1:]:
        if width(f"{cur} {u}") <= limit:
            cur += " " + u
        else:
            out.append(cur)
            cur = indent + u
    return "\n".join(out + [cur])


_LIST = re.compile(r"^(\s*)(- |\* |\d+\. )")


def wrap_markdown(text: str, limit: int = WIDTH) -> str:
    """`text` with every line longer than `limit` wrapped at spaces, except table rows, headings,
    code fences and display math (`$$`). List items continue under their text."""
    out, fenced = [], False
    for line in text.split("\n"):
        if line.startswith("```") or line.strip() == "$$":
            fenced = not fenced
        if fenced or width(line) <= limit or line.lstrip().startswith(("|", "#", "$$", "```")):
            out.append(line)
            continue
        m = _LIST.match(line)
        indent = " " * len(m.group(0)) if m else re.match(r"^\s*", line).group(0)
        out.append(_wrapped(line, limit, indent))
    return "\n".join(out)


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


__all__ = ["WIDTH", "csv_text", "fitted_table", "json_text", "markdown_table", "width", "wrap_markdown"]
