"""Quantities with units, as users type them: `--noise 20um`, `--errors 1mm,0.1deg`.

Every value is converted to SI (m, rad; rad/m for a compliance; a bare number is a gain or a
fraction). A missing or unknown unit is an InputError naming the option: "20" alone could be
metres or micrometres, and guessing is how calibrations go wrong by 10⁶.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import NamedTuple

from ..errors import InputError
from ..model import Unit
from .bounds import MAX_ANGLE, MAX_COMPLIANCE, MAX_GAIN, MAX_LENGTH

LENGTHS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "μm": 1e-6, "nm": 1e-9}
ANGLES = {"rad": 1.0, "mrad": 1e-3, "urad": 1e-6, "µrad": 1e-6, "deg": math.pi / 180.0,
          "arcmin": math.pi / 10800.0, "arcsec": math.pi / 648000.0}
COMPLIANCES = {"rad/m": 1.0, "mrad/m": 1e-3, "urad/m": 1e-6, "µrad/m": 1e-6}
_BOUNDS = {Unit.LENGTH: (MAX_LENGTH, "m"), Unit.ANGLE: (MAX_ANGLE, "rad"), Unit.GAIN: (MAX_GAIN, ""),
           Unit.COMPLIANCE: (MAX_COMPLIANCE, "rad/m")}
_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S*)\s*$")


@dataclass(frozen=True)
class Sizes:
    """One size per unit kind (SI); None where not given."""

    length: float | None = None
    angle: float | None = None
    gain: float | None = None
    compliance: float | None = None

    def of(self, unit: Unit) -> float | None:
        return {Unit.LENGTH: self.length, Unit.ANGLE: self.angle, Unit.GAIN: self.gain,
                Unit.COMPLIANCE: self.compliance}[unit]


def quantity(text: str, where: str) -> tuple[float, Unit]:
    """'20um' -> (2e-5, LENGTH); '0.1deg' -> (0.001745…, ANGLE); '1e-4' -> (1e-4, GAIN)."""
    m = _NUMBER.match(str(text))
    if not m:
        raise InputError(f"expected a number with a unit (e.g. 20um, 1mm, 0.1deg), got {text!r}", where)
    value, unit = float(m.group(1)), m.group(2)
    for table, kind in ((LENGTHS, Unit.LENGTH), (ANGLES, Unit.ANGLE), (COMPLIANCES, Unit.COMPLIANCE)):
        if unit in table:
            v = value * table[unit]
            break
    else:
        if unit:
            units = ", ".join([*LENGTHS, *ANGLES, *COMPLIANCES])
            raise InputError(f"unknown unit {unit!r} in {text!r} (use one of {units}, or none for a gain)", where)
        v, kind = value, Unit.GAIN
    if not math.isfinite(v) or v < 0:
        raise InputError(f"must be a finite size of at least 0, got {text!r}", where)
    bound, unit_si = _BOUNDS[kind]
    if v > bound:  # a unit mistake: products of such sizes overflow (io/bounds.py)
        raise InputError(f"{text!r} is beyond the bound of {bound:g} {unit_si}".rstrip(), where)
    return v, kind


def sizes(text, where: str, need_length: bool = False) -> Sizes:
    """'1mm,0.1deg[,1e-4][,1urad/m]': at most one size per unit kind, in any order."""
    if isinstance(text, Sizes):
        return text
    items = [t for t in str(text).split(",") if t.strip()]
    if not items:
        raise InputError("expected sizes such as 20um or 1mm,0.1deg", where)
    got: dict[Unit, float] = {}
    for item in items:
        v, kind = quantity(item, where)
        if kind in got:
            raise InputError(f"two {kind.value} sizes given ({text!r})", where)
        got[kind] = v
    if need_length and Unit.LENGTH not in got:
        raise InputError(f"give a length (e.g. 20um), got {text!r}", where)
    return Sizes(got.get(Unit.LENGTH), got.get(Unit.ANGLE), got.get(Unit.GAIN), got.get(Unit.COMPLIANCE))


DEFAULT_PRIOR = "1mm,0.1deg"  # how far a real robot may be from nominal, unless said (--errors)


class Noise(NamedTuple):
    """The measurement noise per coordinate: σ of a length row (m) and of an angle row (rad)."""

    length: float
    angle: float


def noise_sizes(text, reach: float, where: str = "--noise") -> Noise:
    """The measurement noise. Without an angle, the rotation rows (pose, general loop) get
    σ_length / L, L the robot's reach: the analysis's own scaling (`Unit.scale`)."""
    if isinstance(text, Noise):
        return text
    s = sizes(text, where, need_length=True)
    if s.length <= 0:
        raise InputError(f"the noise must be larger than 0, got {text!r}", where)
    return Noise(s.length, s.angle if s.angle else s.length / reach)


def format_length(x: float) -> str:
    """A length for reports: µm below 1 mm, mm below 1 m."""
    if x is None or not math.isfinite(x):
        return "-"
    ax = abs(x)
    if ax < 1e-3:
        return f"{x * 1e6:.3g} µm"
    if ax < 1.0:
        return f"{x * 1e3:.4g} mm"
    return f"{x:.4g} m"


__all__ = ["ANGLES", "COMPLIANCES", "DEFAULT_PRIOR", "LENGTHS", "Noise", "Sizes", "format_length", "noise_sizes", "quantity", "sizes"]
