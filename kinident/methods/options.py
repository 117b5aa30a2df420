"""Method options: one frozen dataclass per method that validates itself.

Each field carries its help text and its parser in the field metadata. The CLI builds its
arguments from these dataclasses (an option `rod` becomes `--rod`), and the Python API passes
the same values, as text or as numbers, through the same parsers: both accept and reject
exactly the same things, with the same message naming the option.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from enum import Enum
from typing import Any, Callable

from ..errors import InputError
from ..io.bounds import MAX_LENGTH, MAX_POINTS  # any length a user gives; the unknown points


def option(default: Any = None, *, help: str, parse: Callable[[Any, str], Any] | None = None,
           metavar: str | None = None, flag: bool = False):
    """A dataclass field that is also a command-line option."""
    return field(default=default, metadata={"help": help, "parse": parse, "metavar": metavar, "flag": flag})


def cli_name(name: str) -> str:
    """The command-line spelling of option `name`: plane_known -> --plane-known."""
    return "--" + name.replace("_", "-")


@dataclass(frozen=True)
class Options:
    """Base of every method's options. None means "not given": the method's default applies."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            parse = f.metadata.get("parse")
            if value is not None and parse is not None:
                object.__setattr__(self, f.name, parse(value, cli_name(f.name)))
        self.check()

    def check(self) -> None:
        """Checks across fields (override)."""

    @classmethod
    def names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(cls))

    def given(self) -> dict[str, Any]:
        """The options set (not None), by name."""
        return {f.name: getattr(self, f.name) for f in fields(self) if getattr(self, f.name) is not None}


# -- parsers: (value as given, option name) -> value ----------------------------------------
def _float(text: Any, where: str) -> float:
    if isinstance(text, bool):
        raise InputError(f"expected a number, got {text!r}", where)
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise InputError(f"expected a number, got {_short(text)}", where) from None
    if not math.isfinite(v):
        raise InputError(f"must be finite, got {_short(text)}", where)
    return v


def _short(value: Any) -> str:
    """The value as the user wrote it (text unquoted, so that the CLI and the API say the same)."""
    text = value if isinstance(value, str) else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _items(value: Any, sep: str) -> list:
    if isinstance(value, str):
        return [t.strip() for t in value.split(sep)] if value.strip() else []
    if isinstance(value, (list, tuple)):
        return list(value)
    try:
        return list(value)  # numpy arrays and other sequences
    except TypeError:
        return [value]


def length(value: Any, where: str) -> float:
    """A length in metres, finite, 0 <= value <= MAX_LENGTH."""
    v = _float(value, where)
    if v < 0.0 or v > MAX_LENGTH:
        raise InputError(f"must be a length between 0 and {MAX_LENGTH:g} m, got {v:g}", where)
    return v + 0.0


def vector(n: int, bound: float = MAX_LENGTH) -> Callable[[Any, str], tuple[float, ...]]:
    """n comma-separated numbers (or a sequence), each finite with |x| <= bound."""

    def parse(value: Any, where: str) -> tuple[float, ...]:
        items = _items(value, ",")
        if len(items) != n:
            raise InputError(f"expected {n} comma-separated numbers, got {_short(value)}", where)
        out = tuple(_float(v, where) + 0.0 for v in items)
        if any(abs(v) > bound for v in out):
            raise InputError(f"each number must be within ±{bound:g}, got {_short(value)}", where)
        return out

    return parse


def points(value: Any, where: str) -> tuple[tuple[float, float, float], ...]:
    """Points as 'x,y,z;x,y,z;...' (metres) or a sequence of 3-vectors; at least one."""
    items = _items(value, ";")
    if not items:
        raise InputError("expected at least one point x,y,z", where)
    if len(items) > MAX_POINTS:
        raise InputError(f"{len(items)} points; at most {MAX_POINTS} (3 unknowns each)", where)
    return tuple(vector(3)(p, where) for p in items)


def lengths(value: Any, where: str) -> tuple[float, ...]:
    """Lengths as 'l1,l2,...' (metres) or a sequence; at least one."""
    items = _items(value, ",")
    if not items:
        raise InputError("expected comma-separated lengths", where)
    if len(items) > MAX_POINTS:
        raise InputError(f"{len(items)} lengths; at most {MAX_POINTS}", where)
    return tuple(length(v, where) for v in items)


def choice(*choices: str) -> Callable[[Any, str], str]:
    def parse(value: Any, where: str) -> str:
        if value not in choices:
            raise InputError(f"expected one of {', '.join(choices)}, got {_short(value)}", where)
        return value

    return parse


class Frame(Enum):
    """A measurement frame (the tracker's base frame, the marker on the flange): known, or free
    (its parameters join the unknowns)."""

    KNOWN = "known"
    FREE = "free"


def frame(value: Any, where: str) -> Frame:
    """'known' or 'free' (or a Frame)."""
    if isinstance(value, Frame):
        return value
    return Frame(choice(*(f.value for f in Frame))(value, where))


def flag(value: Any, where: str) -> bool:
    if isinstance(value, bool):
        return value
    raise InputError(f"expected true or false, got {_short(value)}", where)


__all__ = ["Frame", "MAX_LENGTH", "Options", "choice", "cli_name", "flag", "frame", "length", "lengths", "option",
           "points", "vector"]
