"""Poses files: CSV with columns q1..qn (radians or metres), plus `group` and/or `rod`.

A joint column may say its unit: `q1_deg` (degrees) or `q1_rad`; a column `q1` is in the
reader's `angles` (radians unless the caller says degrees: `--angles deg`) for a revolute joint,
in metres for a prismatic one. Degrees are converted exactly (angles.py), so that a file written
in degrees (`poses_csv(..., degrees=...)`) reads back to the same radians.

What a spreadsheet writes is accepted: UTF-8 with or without a byte-order mark, CRLF or LF
line ends, quoted fields, spaces around numbers, trailing blank lines, and trailing columns
without a name whose cells are empty. Anything ambiguous is an error naming the file and the
row (1-based, the header is row 1): a column given twice, a column the method does not use, a
blank line between poses, a semicolon-separated file (a spreadsheet in a locale with decimal
commas), bytes that are not UTF-8. The file is read as a stream, so memory is the poses
themselves (8 bytes per value), not the text.

Reading is bounded at every step, so that no input can take the memory or the time before it
is refused: a regular file or a pipe only (not /dev/zero nor another device), lines of at most
MAX_LINE_CHARS, a header of at most MAX_COLUMNS columns (and the checks of its columns linear
in their number), rows up to `max_rows`: a regular file is first scanned for its line ends
(bytes.count, about 1 GB/s), so that one with too many rows is refused before it is parsed;
a pipe is refused at the first row beyond the bound.
"""
from __future__ import annotations

import csv
import math
import os
import re
import stat
from collections import Counter
from contextlib import contextmanager

import numpy as np

from ..errors import InputError
from .angles import degrees_text, radians_from_text
from .bounds import MAX_COLUMNS, MAX_LINE_CHARS, MAX_POSES

PROGRESS_ROWS = 100_000  # report progress every so many rows
_CHUNK = 65_536  # rows per block of the growing arrays
_JOINT = re.compile(r"q([0-9]+)(?:_(deg|rad))?")  # ASCII digits: q² or q٣ are not joint columns (int() reads '٣' as 3)
ANGLES = ("rad", "deg")  # the units a joint angle column may be in
_UNDECODED = re.compile("[\udc80-\udcff]")  # a byte that is not UTF-8, kept by errors="surrogateescape"


def read_poses(path: str, n: int, extra: tuple[str, ...] = (), optional: tuple[int, ...] = (),
               allowed: tuple[str, ...] = (), max_rows: int | None = MAX_POSES, progress=None,
               ignored: list | None = None, joints: tuple[str, ...] | None = None, angles: str = "rad",
               revolute: tuple[int, ...] = ()):
    """Read a poses file. Returns (Q (N, n), {column: values}) for the columns in `extra`
    (required) and `allowed` (read when present). `optional` lists joint indices (0-based)
    that may be absent, e.g. a passive hinge, and then read as 0. `max_rows`: more poses are
    an error (checked while reading, before the memory is spent). Any other named column is
    refused, unless `ignored` is a list: then such columns are skipped (not parsed) and their
    names appended to it (measured-data logs carry timestamps and the like). `joints`: the
    names of the n joint columns when they are not q1..qn (a data file mapped by name).
    `revolute` lists the joint indices (0-based) that are angles: their columns are in `angles`
    (rad or deg) unless named `qK_deg` or `qK_rad`; Q comes back in SI (radians, metres).

    Every problem is an InputError naming the file and the row.
    """
    path = str(path)
    if max_rows is not None:
        check_row_count(path, max_rows)
    with _rows(path) as reader:
        return _read(reader, path, n, extra, optional, allowed, max_rows, progress, ignored, joints, angles,
                     frozenset(revolute))


def read_header(path) -> list[str]:
    """The column names of a CSV file (stripped), checked as `read_poses` checks them."""
    path = str(path)
    with _rows(path) as reader:
        return _header(reader, path)


@contextmanager
def _rows(path: str):
    """A csv.reader over the file's bounded lines, its problems turned into InputErrors naming
    the file and row."""
    check_readable(path)
    try:
        fh = open(path, newline="", encoding="utf-8-sig", errors="surrogateescape")
    except OSError as exc:
        raise InputError(f"cannot read ({exc.strerror or exc})", path) from None
    with fh:
        reader = csv.reader(_lines(fh, path))
        try:
            yield reader
        except csv.Error as exc:
            raise InputError(f"not a CSV row ({exc})", f"{path}: row {reader.line_num}") from None
        except OSError as exc:
            raise InputError(f"cannot read ({exc.strerror or exc})", path) from None


def check_readable(path: str) -> None:
    """A CSV input is a regular file or a pipe: a device (/dev/zero never ends), a folder or a
    socket is refused before it is read."""
    try:
        mode = os.stat(path).st_mode
    except OSError as exc:
        raise InputError(f"cannot read ({exc.strerror or exc})", path) from None
    if stat.S_ISDIR(mode):
        raise InputError("is a folder; give a CSV file", path)
    if not (stat.S_ISREG(mode) or stat.S_ISFIFO(mode)):
        raise InputError("not a regular file or a pipe (a device or a socket); give a CSV file", path)


SCAN_BYTES = 1 << 23  # the line-end scan reads 8 MiB at a time
_TRAILING = b" \t\r\n,"  # bytes of the trailing blank rows a spreadsheet leaves (allowed)


def check_row_count(path: str, max_rows: int) -> None:
    """Refuse a regular file with more than `max_rows` poses before parsing it (the parser
    would spend ~5 µs a row to reach the bound). Rows are the line ends up to the file's last
    byte of content (trailing blank rows are allowed), less the header. A file with an empty
    line inside is left to the parser, which names that line; a pipe cannot be read twice and is
    bounded while it is parsed."""
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):
            return
        with open(path, "rb") as fh:
            end = _content_end(fh)
            lines, inner_blank, last = 0, False, b""
            fh.seek(0)
            left = end
            while left > 0:
                block = fh.read(min(SCAN_BYTES, left))
                if not block:
                    break
                left -= len(block)
                lines += block.count(b"\n")
                joined = last + block
                inner_blank = inner_blank or b"\n\n" in joined or b"\n\r\n" in joined
                last = block[-2:]
    except OSError:
        return  # the reader reports it, naming the file
    rows = lines + (end > 0) - 1  # the last row of content need not end its line
    if rows > max_rows and not inner_blank:
        raise InputError(f"{rows:,} rows of poses; this tool takes at most {max_rows:,} (refused before reading them)",
                         path)


def _content_end(fh) -> int:
    """The offset after the file's last byte that is not a trailing blank (space, tab, line end
    or the commas of empty cells)."""
    end = fh.seek(0, os.SEEK_END)
    while end > 0:
        start = max(0, end - 4096)
        fh.seek(start)
        tail = fh.read(end - start).rstrip(_TRAILING)
        if tail:
            return start + len(tail)
        end = start
    return 0


def _lines(fh, path: str):
    """The file's lines, each read with a bound (a line without an end cannot fill the memory)
    and checked for bytes that are not UTF-8 (named with their line, in one pass: a pipe cannot
    be read twice)."""
    k = 0
    while True:
        line = fh.readline(MAX_LINE_CHARS + 2)  # + the line end, \r\n
        if not line:
            return
        k += 1
        if len(line) > MAX_LINE_CHARS and len(line.rstrip("\r\n")) > MAX_LINE_CHARS:
            raise InputError(f"a line longer than {MAX_LINE_CHARS:,} characters: not a CSV file of poses or data",
                             f"{path}: row {k}")
        if not line.isascii():
            bad = _UNDECODED.search(line)
            if bad is not None:
                raise InputError(f"not UTF-8 text (byte {ord(bad.group()) - 0xdc00:#04x}); save the file as UTF-8 CSV",
                                 f"{path}: row {k}")
        yield line


def _header(reader, path: str) -> list[str]:
    """The header row, stripped and checked (empty, semicolons, too wide, names given twice)."""
    header = next(reader, None)
    if header is None or not any(c.strip() for c in header):
        raise InputError("empty file (expected a header q1..qn)", path)
    header = [h.strip() for h in header]
    at1 = f"{path}: row {reader.line_num}"
    if len(header) == 1 and ";" in header[0]:
        raise InputError("semicolon-separated; export the file as comma-separated with a decimal point", at1)
    if len(header) > MAX_COLUMNS:  # refused before any check that looks at every column
        raise InputError(f"{len(header):,} columns; a poses or data file has at most {MAX_COLUMNS:,}", at1)
    dup = sorted(h for h, k in Counter(header).items() if h and k > 1)
    if dup:
        raise InputError(f"column {dup[0]!r} is given twice", at1)
    return header


def _read(reader, path, n, extra, optional, allowed, max_rows, progress, ignored, joints, angles, revolute):
    if angles not in ANGLES:
        raise InputError(f"expected rad or deg, got {angles!r}", "--angles")
    header = _header(reader, path)
    at1 = f"{path}: row {reader.line_num}"
    want = [f"q{i + 1}" for i in range(n)] if joints is None else list(joints)
    expected = f"q1..q{n}" if joints is None else ", ".join(want)
    degrees = set(revolute) if angles == "deg" else set()
    if joints is None:
        want, degrees = _joint_columns(header, n, revolute, degrees, at1)
    missing = [c for k, c in enumerate(want) if c not in header and k not in optional]
    if missing:
        raise InputError(f"missing column(s) {', '.join(missing)}; expected {expected}"
                         + (f" and {', '.join(extra)}" if extra else ""), at1)
    for c in extra:
        if c not in header:
            raise InputError(f"missing column {c!r} (this method needs it)", at1)
    known = set(want) | set(extra) | set(allowed)
    unnamed = [k for k, h in enumerate(header) if not h]
    unknown = [h for h in header if h and h not in known]
    if unknown and ignored is not None:
        ignored.extend(unknown)
    elif unknown:
        cols = expected + "".join(f", {c}" for c in (*extra, *allowed))
        raise InputError(f"column {unknown[0]!r} is not used here (the columns are {cols})", at1)
    pos = {c: k for k, c in enumerate(header) if c}  # the columns are distinct (checked above)
    qpos = [(k, pos[c]) for k, c in enumerate(want) if c in pos and k not in degrees]
    dpos = [(k, pos[c]) for k, c in enumerate(want) if c in pos and k in degrees]
    cpos = [(c, pos[c]) for c in (*extra, *allowed) if c in pos]
    width = len(header)
    named_width = max(k for k, h in enumerate(header) if h) + 1

    blocks, cblocks = [], {c: [] for c, _ in cpos}
    Q = np.zeros((_CHUNK, n))
    C = {c: np.zeros(_CHUNK) for c, _ in cpos}
    fill, total, blank_at = 0, 0, None
    for row in reader:
        r = reader.line_num
        if not any(f.strip() for f in row):
            blank_at = blank_at or r  # trailing blank lines are fine; one before a pose is not
            continue
        if blank_at is not None:
            raise InputError("blank line between poses", f"{path}: row {blank_at}")
        if len(row) != width and not (named_width <= len(row) < width):  # only trailing unnamed cells may be absent
            raise InputError(f"{len(row)} fields, header has {width}", f"{path}: row {r}")
        for k in unnamed:
            if k < len(row) and row[k].strip():
                raise InputError(f"a value ({_short(row[k])}) in a column without a name", f"{path}: row {r}")
        if max_rows is not None and total >= max_rows:
            raise InputError(f"more than {max_rows:,} poses; this tool takes at most {max_rows:,}", f"{path}: row {r}")
        for k, j in qpos:
            Q[fill, k] = _number(row[j], path, r, want[k])
        for k, j in dpos:  # degrees: checked as numbers, then converted exactly
            _number(row[j], path, r, want[k])
            Q[fill, k] = radians_from_text(row[j])
        for c, j in cpos:
            C[c][fill] = _number(row[j], path, r, c)
        fill += 1
        total += 1
        if fill == _CHUNK:
            blocks.append(Q)
            for c in C:
                cblocks[c].append(C[c])
            Q, C, fill = np.zeros((_CHUNK, n)), {c: np.zeros(_CHUNK) for c in C}, 0
        if progress and total % PROGRESS_ROWS == 0:
            progress(f"reading {path}: {total:,} poses")
    if total == 0:
        raise InputError("no poses (only a header)", path)
    Q = np.concatenate([*blocks, Q[:fill]])
    cols = {c: np.concatenate([*cblocks[c], C[c][:fill]]) for c in C}
    return Q, cols


def _joint_columns(header, n: int, revolute, degrees: set, at1: str) -> tuple[list[str], set]:
    """(the joint column of each joint, the joints read in degrees) of a file with q-named
    joint columns: `qK`, or `qK_deg` / `qK_rad` saying their own unit (one of them per joint)."""
    digits = [c.split("_", 1)[0][1:] for c in header]
    odd = next((c for c, d in zip(header, digits) if c[:1] == "q" and d.isdigit() and not d.isascii()), None)
    if odd is not None:  # q² or q٣: a joint column spelt with a digit that is not 0-9
        raise InputError(f"column {odd!r} names a joint with a digit that is not 0-9; the joint columns are "
                         f"q1..q{n}", at1)
    found = [(c, _JOINT.fullmatch(c)) for c in header]
    qcols = [(c, int(m.group(1)), m.group(2)) for c, m in found if m]
    seen: dict[int, str] = {}
    for c, k, _ in qcols:
        if k in seen:
            raise InputError(f"joint {k} is given twice ({seen[k]} and {c})", at1)
        seen[k] = c
    if len(qcols) > n or any(not 1 <= k <= n for _, k, _ in qcols):
        names = ", ".join(c for c, _, _ in qcols)
        raise InputError(f"wrong joint columns: {names} for a {n}-joint model (expected q1..q{n})", at1)
    want = [f"q{i + 1}" for i in range(n)]
    degrees = set(degrees)
    for c, k, unit in qcols:
        want[k - 1] = c
        if unit is not None and k - 1 not in revolute:
            raise InputError(f"column {c!r}: joint {k} is not revolute (a prismatic joint is in metres: name it "
                             f"q{k})", at1)
        if unit == "deg":
            degrees.add(k - 1)
        elif unit == "rad":
            degrees.discard(k - 1)
    return want, degrees


def _short(text: str) -> str:
    return repr(text) if len(text) <= 40 else repr(text[:37] + "...")


def _number(text: str, path: str, row: int, col: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"not a number ({_short(text)}) in column {col}", f"{path}: row {row}") from None
    if not math.isfinite(v):
        raise InputError(f"{_short(text)} in column {col} (must be finite)", f"{path}: row {row}")
    return v


def check_candidates_differ(Q, where: str) -> None:
    """Candidates that are all one pose (a file of one row repeated) leave nothing to choose:
    refused, naming the file, before any selection starts."""
    Q = np.asarray(Q)
    if len(Q) > 1 and bool(np.all(Q == Q[:1])):
        raise InputError(f"all {len(Q):,} candidates are the same pose: there is nothing to choose from; "
                         "give candidate poses that differ", where)


def poses_csv(columns, degrees=()) -> str:
    """Poses as CSV text, from a mapping column -> values (q1..qn, group, rod) or an (N, n)
    array of joint values, SI. Floats are written with 17 significant digits, so that reading
    the file back gives the same floats; `group` is written as whole numbers. `degrees`: the
    columns (radians) to write in degrees, named `qK_deg` so that the file says its unit, with
    the digits that read back to the same radians (angles.py)."""
    if not isinstance(columns, dict):
        Q = np.atleast_2d(np.asarray(columns, dtype=float))
        columns = {f"q{i + 1}": Q[:, i] for i in range(Q.shape[1])}
    degrees = set(degrees)
    head = list(columns)
    n = len(next(iter(columns.values()))) if columns else 0
    out = [",".join(f"{c}_deg" if c in degrees else c for c in head)]
    for k in range(n):
        out.append(",".join(str(int(columns[c][k])) if c == "group" else
                            degrees_text(columns[c][k]) if c in degrees else repr(float(columns[c][k]) + 0.0)
                            for c in head))
    return "\n".join(out) + "\n"
