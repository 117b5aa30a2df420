"""Joint angles in degrees in CSV files, converted exactly.

A float64 in degrees cannot hold every float64 in radians (in some binades the degree grid is
coarser than the radian grid times 180/π), so a file of 17-digit degrees would not read back to
the radians it was written from. Here a degree value is read as its exact decimal times π/180
(50 digits), rounded once to the nearest float64; and it is written with the fewest significant
digits (at least 15, at most 25) whose value, read that way, gives the radian float back. So a
file written in degrees reads back to the same floats, bit for bit, as a file in radians does.
The reader costs about 2 µs per degree value (Python's `decimal`, in C) on top of the parse.
"""
from __future__ import annotations

from decimal import Context, Decimal

_PI = Decimal("3.14159265358979323846264338327950288419716939937510582097494459")
_CTX = Context(prec=50)  # 50 digits: the product's rounding error (1e-50) never decides a float64's rounding
RAD_PER_DEG = _CTX.divide(_PI, Decimal(180))
DEG_PER_RAD = _CTX.divide(Decimal(180), _PI)
MIN_DIGITS, MAX_DIGITS = 15, 25  # 25 digits (relative 1e-25) always give the float back


def radians_from_text(text: str) -> float:
    """The radians of a degree value written as decimal text (the caller has checked that it
    is a finite number): the exact decimal times π/180, rounded once."""
    return float(_CTX.multiply(Decimal(text.strip()), RAD_PER_DEG))


def degrees_text(q: float) -> str:
    """A radian value as degree text that `radians_from_text` reads back to exactly `q`."""
    q = float(q) + 0.0
    if q == 0.0:
        return "0.0"
    exact = _CTX.multiply(Decimal(q), DEG_PER_RAD)  # Decimal(q) is q's exact binary value
    for digits in range(MIN_DIGITS, MAX_DIGITS + 1):
        text = _decimal_text(Context(prec=digits).plus(exact))
        if radians_from_text(text) == q:
            return text
    return _decimal_text(Context(prec=MAX_DIGITS).plus(exact))  # not reached: 25 digits always suffice


def _decimal_text(d: Decimal) -> str:
    """Decimal text as Python writes floats: no trailing zeros, an exponent only when large or small."""
    d = d.normalize(_CTX)
    if not -4 <= d.adjusted() < 16:  # as Python writes floats (repr)
        return format(d, "e")
    text = format(d, "f")
    return text if "." in text else text + ".0"


__all__ = ["DEG_PER_RAD", "RAD_PER_DEG", "degrees_text", "radians_from_text"]
