"""Data files as they come off the instrument: their own column names mapped onto the columns
a method reads (q1..qn, x, y, z, qx, qy, qz, qw, group, rod, plane), with their units.

    joints:      [joint_1, joint_2, ...]             the joint columns, q1..qn in order
    position:    [x_t + x_dif, y_t + y_dif, z_t + z_dif]   or {x: ..., y: ..., z: ...}
    orientation: [qx, qy, qz, qw]                    a unit quaternion, scalar last (pose method)
    group, rod, plane: a column each
    units:       {joints: deg|rad, position: mm|m, rod: mm|m}

Each measured value is a column name or a sum or difference of columns (`x_t + x_dif`,
`-z_raw`): names, `+`, `-` (or `−`), and double quotes around a name that holds a `+` or `-`
(a name that is itself a column of the file needs none). No other arithmetic, and nothing is
evaluated. What is not mapped keeps its own name (`x` is read from a column `x`). The file is
read by the poses-file reader (`read_poses`: the same bounds and row checks, errors naming the
file, the row and the column); errors in the mapping name its key (`exp.yaml: data.position.x`).
"""
from __future__ import annotations

import difflib
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

from ..errors import InputError
from .bounds import MAX_POSES
from .poses_file import read_header, read_poses
from .robot_file import LENGTH_UNITS

ANGLE_UNITS = {"rad": 1.0, "deg": math.pi / 180.0}
GROUPS = {"position": ("x", "y", "z"), "orientation": ("qx", "qy", "qz", "qw")}
LABELS = ("group", "rod", "plane")
UNITS = {"joints": ANGLE_UNITS, "position": LENGTH_UNITS, "rod": LENGTH_UNITS}
MAX_TERMS = 32  # columns in one sum: an instrument's value is a few columns, never dozens
MINUS = ("-", "\u2212")


@dataclass(frozen=True, kw_only=True)
class DataSpec:
    """A data file and how to read its columns (see the module docstring). It stands for the
    file wherever a data path goes (`os.fspath`, `str`): `calibrate(..., data=spec)`.

    `units.joints` converts the revolute joint columns (prismatic ones are in metres); without
    it the reader's `angles` applies. `where` names the mapping in errors (`exp.yaml: data`).
    `file` may be None in an experiment file whose data file is given on the command line."""

    file: str | os.PathLike | None = None
    joints: tuple[str, ...] | None = None
    position: tuple[str, ...] | Mapping[str, str] | None = None
    orientation: tuple[str, ...] | Mapping[str, str] | None = None
    group: str | None = None
    rod: str | None = None
    plane: str | None = None
    units: Mapping[str, str] = field(default_factory=dict)
    where: str = "data"

    def __post_init__(self) -> None:
        if self.joints is not None:
            object.__setattr__(self, "joints", _names(self.joints, f"{self.where}.joints"))
        if not isinstance(self.units, Mapping):
            raise InputError(f"expected a mapping such as {{joints: deg, position: mm}}, got {_short(self.units)}",
                             f"{self.where}.units")
        for group, unit in self.units.items():
            if group not in UNITS:
                raise InputError(f"unknown group {_short(group)}{_near(group, UNITS)} (units are given for "
                                 f"{', '.join(UNITS)})", f"{self.where}.units")
            if unit not in UNITS[group]:
                raise InputError(f"expected {' or '.join(UNITS[group])}, got {_short(unit)}",
                                 f"{self.where}.units.{group}")
        self.columns()  # the expressions parse, or the spec is refused here

    def __fspath__(self) -> str:
        if self.file is None:
            raise InputError("no data file: give it on the command line (--data, --validate) or as file:",
                             f"{self.where}.file")
        return os.fspath(self.file)

    def __str__(self) -> str:
        return str(self.file) if self.file is not None else f"{self.where} (no file)"

    def with_file(self, file) -> "DataSpec":
        return replace(self, file=file)

    def columns(self) -> dict[str, tuple[str, str, tuple[tuple[int, str], ...]]]:
        """{target column: (key for errors, expression as written, ((sign, column), ...))}."""
        out = {}
        for group, targets in GROUPS.items():
            value = getattr(self, group)
            if value is None:
                continue
            key = f"{self.where}.{group}"
            if isinstance(value, Mapping):
                extra = [k for k in value if k not in targets]
                if extra:
                    raise InputError(f"unknown coordinate {_short(extra[0])} (expected {', '.join(targets)})", key)
                items = list(value.items())
            elif isinstance(value, (list, tuple)):
                if len(value) != len(targets):
                    raise InputError(f"expected {len(targets)} columns ({', '.join(targets)}), got {len(value)}", key)
                items = list(zip(targets, value))
            else:
                raise InputError(f"expected a list of {len(targets)} columns or a mapping {{{targets[0]}: ...}}, got "
                                 f"{_short(value)}", key)
            for target, text in items:
                out[target] = (f"{key}.{target}", text, parse_expression(text, f"{key}.{target}"))
        for label in LABELS:
            text = getattr(self, label)
            if text is not None:
                out[label] = (f"{self.where}.{label}", text, parse_expression(text, f"{self.where}.{label}"))
        return out


def parse_expression(text, where: str) -> tuple[tuple[int, str], ...]:
    """A column name or a sum or difference of them, as ((sign, name), ...): `x_t + x_dif`,
    `-z`, `"a-b" - c`. Names, + and - (or −) only; whitespace around a name is not part of it."""
    if not isinstance(text, str) or not text.strip():
        raise InputError(f"expected a column name or a sum of columns, got {_short(text)}", where)
    terms, sign, expect_name, k = [], 1, True, 0
    while k < len(text):
        ch = text[k]
        if ch.isspace():
            k += 1
        elif ch == "+" or ch in MINUS:
            if not expect_name:
                sign, expect_name = (1 if ch == "+" else -1), True
            elif terms or sign != 1:  # "a + + b", "--a": two signs in a row
                raise InputError(f"two signs in a row in {text!r}", where)
            else:
                sign = 1 if ch == "+" else -1  # a leading sign
            k += 1
        elif not expect_name:
            raise InputError(f"expected + or - before {text[k:]!r} in {text!r}", where)
        else:
            if ch == '"':
                end = text.find('"', k + 1)
                if end < 0:
                    raise InputError(f"unclosed quote in {text!r}", where)
                name, k = text[k + 1:end], end + 1
            else:
                end = k
                while end < len(text) and text[end] not in ('+', '"', *MINUS):
                    end += 1
                name, k = text[k:end].strip(), end
            if not name:
                raise InputError(f"empty column name in {text!r}", where)
            if any(name == n for _, n in terms):
                raise InputError(f"column {name!r} appears twice in {text!r}", where)
            terms.append((sign, name))
            sign, expect_name = 1, False
        if len(terms) > MAX_TERMS:
            raise InputError(f"more than {MAX_TERMS} columns in one sum", where)
    if expect_name:
        raise InputError(f"expected a column name after the last sign in {text!r}", where)
    return tuple(terms)


def read_mapped(spec: DataSpec, n: int, labels=(), measured=(), optional=(), revolute=(), angles: str = "rad",
                allowed=(), max_rows: int = MAX_POSES):
    """(Q (N, n) in SI, {target column: values} in SI, [columns skipped]) of a mapped data file:
    the same result `read_data` gives for a file with the standard columns."""
    path = os.fspath(spec)
    mapped = spec.columns()
    reads = (*labels, *measured)
    for target, (key, _, _) in mapped.items():
        if target not in reads and target not in allowed:
            what = ", ".join(reads) if reads else "only the joint readings"
            raise InputError(f"this method does not read {target} (it reads {what})", key)
    header = read_header(path)
    have = set(header)
    sources = {}  # target -> ((sign, column), ...)
    for target in (*reads, *allowed):
        if target in mapped:
            key, text, terms = mapped[target]
            if text.strip() in have:  # a column whose name holds a sign, written plainly
                terms = ((1, text.strip()),)
            for _, name in terms:
                if name not in have:
                    raise InputError(f"column {name!r} is not in {path}{_near(name, header)}", key)
            sources[target] = terms
        elif target in reads or target in have:  # unmapped: the column of that name (read_poses checks it)
            sources[target] = ((1, target),)
    names = _joint_names(spec, n, optional, header, path)
    extra = tuple(dict.fromkeys(c for t in reads for _, c in sources[t]))
    maybe = tuple(dict.fromkeys(c for t in allowed if t in sources for _, c in sources[t]))
    skipped: list[str] = []
    unit = spec.units.get("joints", angles)
    if unit not in ANGLE_UNITS:
        raise InputError(f"expected rad or deg, got {unit!r}", "--angles")
    Q, raw = read_poses(path, n, extra, optional, allowed=maybe, ignored=skipped, joints=names, max_rows=max_rows,
                        angles=unit, revolute=tuple(revolute))
    cols = {}
    for target, terms in sources.items():
        values = raw[terms[0][1]] if terms[0][0] == 1 else -raw[terms[0][1]]
        for sign, c in terms[1:]:
            values = values + raw[c] if sign == 1 else values - raw[c]
        scale = _scale(spec, target)
        cols[target] = values * scale if scale != 1.0 else values
    return Q, cols, skipped


def _scale(spec: DataSpec, target: str) -> float:
    if target in GROUPS["position"]:
        return LENGTH_UNITS[spec.units.get("position", "m")]
    if target == "rod":
        return LENGTH_UNITS[spec.units.get("rod", "m")]
    return 1.0


def _joint_names(spec: DataSpec, n: int, optional, header: list[str], path: str) -> tuple[str, ...] | None:
    """The n joint column names: the mapped ones (all n, or the sensed ones when passive joints
    are absent), passive joints keeping their own q-name; None for q1..qn."""
    if spec.joints is None:
        return None
    key = f"{spec.where}.joints"
    sensed = [k for k in range(n) if k not in optional]
    given = list(spec.joints)
    if len(given) == n:
        at = list(range(n))
    elif len(given) == len(sensed):
        at = sensed
    else:
        counts = f"{n}" if len(sensed) == n else f"{len(sensed)} (the sensed joints) or {n}"
        raise InputError(f"{len(given)} columns for a {n}-joint model (expected {counts})", key)
    for name in given:
        if name not in header:
            raise InputError(f"column {name!r} is not in {path}{_near(name, header)}", key)
    names = [f"q{k + 1}" for k in range(n)]
    for k, name in zip(at, given):
        names[k] = name
    return tuple(names)


def _names(value, where: str) -> tuple[str, ...]:
    if isinstance(value, str) or not isinstance(value, (list, tuple)) or not value:
        raise InputError(f"expected a list of column names, got {_short(value)}", where)
    out: dict[str, None] = {}
    for v in value:
        if not isinstance(v, str) or not v.strip():
            raise InputError(f"expected a column name, got {_short(v)}", where)
        if v.strip() in out:
            raise InputError(f"column {v.strip()!r} is given twice", where)
        out[v.strip()] = None
    return tuple(out)


def _near(name, choices) -> str:
    near = difflib.get_close_matches(str(name), [str(c) for c in choices], n=1)
    return f" (did you mean {near[0]!r}?)" if near else ""


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


__all__ = ["DataSpec", "parse_expression", "read_mapped"]
