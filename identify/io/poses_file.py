"""Poses files: CSV with columns q1..qn (radians or metres), plus `group` and/or `rod`."""
from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from ..errors import InputError


def read_poses(path: str, n: int, extra: tuple[str, ...] = (), optional: tuple[int, ...] = ()):
    """Read a poses file. Returns (Q (N, n), {column: values}). `optional` lists joint indices
    (0-based) that may be absent, e.g. a passive hinge, and then read as 0.

    Every problem is an InputError naming the file and the row (1-based, header = row 1).
    """
    p = Path(path)
    try:
        text = p.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read ({exc.strerror or exc})", path) from None
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise InputError("empty file (expected a header q1..qn)", path)
    header = [h.strip() for h in rows[0]]
    want = [f"q{i + 1}" for i in range(n)]
    missing = [c for k, c in enumerate(want) if c not in header and k not in optional]
    if missing:
        raise InputError(f"missing column(s) {', '.join(missing)}; expected q1..q{n}"
                         + (f" and {', '.join(extra)}" if extra else ""), f"{path}: row 1")
    qcols = [c for c in header if c.startswith("q") and c[1:].isdigit()]
    if len(qcols) > n or any(int(c[1:]) > n for c in qcols):
        raise InputError(f"wrong number of joint columns: {len(qcols)} (q-columns) for a {n}-joint model",
                         f"{path}: row 1")
    for c in extra:
        if c not in header:
            raise InputError(f"missing column {c!r} (this method needs it)", f"{path}: row 1")
    pos = {c: header.index(c) for c in header}
    data = rows[1:]
    if not data:
        raise InputError("no poses (only a header)", path)
    Q = np.zeros((len(data), n))
    cols = {c: np.zeros(len(data)) for c in extra}
    for r, row in enumerate(data, start=2):
        if len(row) != len(header):
            raise InputError(f"{len(row)} fields, header has {len(header)}", f"{path}: row {r}")
        for k, c in enumerate(want):
            if c in pos:
                Q[r - 2, k] = _number(row[pos[c]], path, r, c)
        for c in extra:
            cols[c][r - 2] = _number(row[pos[c]], path, r, c)
    return Q, cols


def _number(text: str, path: str, row: int, col: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"not a number ({text!r}) in column {col}", f"{path}: row {row}") from None
    if not math.isfinite(v):
        raise InputError(f"{text!r} in column {col} (must be finite)", f"{path}: row {row}")
    return v


def poses_csv(columns) -> str:
    """Poses as CSV text, from a mapping column -> values (q1..qn, group, rod) or an (N, n)
    array of joint values. Floats are written with 17 significant digits, so that reading the
    file back gives the same floats; `group` is written as whole numbers."""
    if not isinstance(columns, dict):
        Q = np.atleast_2d(np.asarray(columns, dtype=float))
        columns = {f"q{i + 1}": Q[:, i] for i in range(Q.shape[1])}
    head = list(columns)
    n = len(next(iter(columns.values()))) if columns else 0
    out = [",".join(head)]
    for k in range(n):
        out.append(",".join(str(int(columns[c][k])) if c == "group" else repr(float(columns[c][k])) for c in head))
    return "\n".join(out) + "\n"
