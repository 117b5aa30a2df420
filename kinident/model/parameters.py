"""Parameters as records: every parameter the model compiles knows its family, its joint, its
unit kind and its display forms, so that no other code has to read meaning out of a name.

Names follow the reference tables (docs/reference-tables.md): `a0`, `d1`, `alpha0`, `theta1` in code and JSON; `A0`, `D1`, `α0`, `θ1`
in tables; ``a_{0}``, ``\\alpha_{0}`` in LaTeX.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np


class Family(Enum):
    """What a parameter describes."""

    A = "a"  # link length (common normal)
    D = "d"  # link offset along a joint axis
    ALPHA = "alpha"  # link twist
    THETA = "theta"  # joint angle offset
    BETA = "beta"  # Hayati's twist about y at parallel axes
    X = "x"  # URDF joint placement (convention "urdf"): origin x of joint i in link i-1
    Y = "y"
    Z = "z"
    ROLL = "roll"  # placement rotation Rz(yaw)·Ry(pitch)·Rx(roll), as a URDF origin's rpy
    PITCH = "pitch"
    YAW = "yaw"
    GAIN = "gain"  # joint transducer gain k_i (θ = k·q + offset)
    COMPLIANCE = "compliance"  # joint compliance under gravity c_i (level 3, non-geometric; kinematics/fk.py)
    BASE = "base"  # base (or tracker) frame
    TOOL = "tool"  # tool point or frame on the last link
    METHOD = "method"  # an unknown of the measurement method (a point, a plane)


class Unit(Enum):
    """The unit kind of a parameter (or of a residual row). SI: metres, radians."""

    LENGTH = "length"
    ANGLE = "angle"
    GAIN = "gain"  # dimensionless
    COMPLIANCE = "compliance"  # rad of joint deflection per metre of gravity lever (kinematics/fk.py)

    @property
    def si(self) -> str:
        return {"length": "m", "angle": "rad", "gain": "", "compliance": "rad/m"}[self.value]

    def scale(self, L: float) -> float:
        """SI value per scaled unit: THE column-scaling rule of the analysis, the pose selection,
        the fit and the predicted accuracy (Kelmar & Khosla's normalisation by a characteristic
        length L, the robot's reach). A length is measured in units of L and an angle as an arc
        of radius L (1 rad); gains are dimensionless (1). A compliance c (rad per metre of
        gravity lever) enters as θ = c·τ with τ ~ L, so c·L is the angle it causes: its unit is
        1/L. Residual rows are divided by the same factor (length rows by L), which makes every
        entry of a scaled Jacobian dimensionless: a file in mm and one in m give the same matrix.
        """
        return {Unit.LENGTH: L, Unit.ANGLE: 1.0, Unit.GAIN: 1.0, Unit.COMPLIANCE: 1.0 / L}[self]


def unit_scales(items, L: float) -> np.ndarray:
    """(k,) SI value per scaled unit (`Unit.scale`) of parameters, or of units (residual rows
    are divided by these)."""
    return np.array([(u if isinstance(u, Unit) else u.unit).scale(L) for u in items], dtype=float)


# Families switched on beyond the four link families (and beta) of every robot.
OPTIONAL_FAMILIES = (Family.GAIN, Family.BASE, Family.TOOL, Family.COMPLIANCE)

_GREEK = {Family.ALPHA: ("α", r"\alpha"), Family.THETA: ("θ", r"\theta"), Family.BETA: ("β", r"\beta")}
# The placement families of the "urdf" convention, in table order.
PLACEMENT_FAMILIES = (Family.X, Family.Y, Family.Z, Family.ROLL, Family.PITCH, Family.YAW)
_LINK_UNITS = {Family.A: Unit.LENGTH, Family.D: Unit.LENGTH, Family.ALPHA: Unit.ANGLE, Family.THETA: Unit.ANGLE,
               Family.BETA: Unit.ANGLE, Family.GAIN: Unit.GAIN, Family.COMPLIANCE: Unit.COMPLIANCE,
               Family.X: Unit.LENGTH, Family.Y: Unit.LENGTH, Family.Z: Unit.LENGTH, Family.ROLL: Unit.ANGLE,
               Family.PITCH: Unit.ANGLE, Family.YAW: Unit.ANGLE}
_LINK_PREFIX = {Family.A: "a", Family.D: "d", Family.ALPHA: "alpha", Family.THETA: "theta", Family.BETA: "beta",
                Family.GAIN: "k", Family.COMPLIANCE: "c", **{f: f.value for f in PLACEMENT_FAMILIES}}
FRAME_AXES = ("x", "y", "z", "roll", "pitch", "yaw")


@dataclass(frozen=True)
class Parameter:
    """One parameter of a model or of a method."""

    name: str  # code and JSON name: a0, alpha0, theta1, base_x, point1_x
    family: Family
    unit: Unit
    joint: int | None = None  # 1-based joint row it belongs to (None: base, tool, method)
    symbol: str = ""  # table name: A0, α0, θ1
    latex: str = ""

    @property
    def is_length(self) -> bool:
        return self.unit is Unit.LENGTH


def link_parameter(family: Family, index: int, joint: int) -> Parameter:
    """A link parameter: `index` is the printed index (i−1 for MDH's a and α), `joint` the row."""
    prefix = _LINK_PREFIX[family]
    if family in _GREEK:
        sym, tex = _GREEK[family]
        symbol, latex = f"{sym}{index}", f"{tex}_{{{index}}}"
    elif family in PLACEMENT_FAMILIES:  # x1, roll1: as a URDF origin names them
        tex = prefix if len(prefix) == 1 else rf"\mathrm{{{prefix}}}"
        symbol, latex = f"{prefix}{index}", f"{tex}_{{{index}}}"
    else:
        symbol, latex = f"{prefix.upper()}{index}", f"{prefix}_{{{index}}}"
    return Parameter(f"{prefix}{index}", family, _LINK_UNITS[family], joint, symbol, latex)


def frame_parameter(family: Family, axis: str) -> Parameter:
    """A base or tool frame parameter: base_x ... base_yaw, tool_x ... tool_yaw."""
    part = family.value
    unit = Unit.LENGTH if axis in ("x", "y", "z") else Unit.ANGLE
    sub = axis if len(axis) == 1 else rf"\mathrm{{{axis}}}"
    return Parameter(f"{part}_{axis}", family, unit, None, f"{part}_{axis}", rf"\mathrm{{{part}}}_{{{sub}}}")


def method_parameter(name: str, unit: Unit, symbol: str | None = None) -> Parameter:
    """An unknown of a measurement method (the touched point, the plane)."""
    head, _, tail = name.partition("_")
    latex = rf"\mathrm{{{head}}}_{{\mathrm{{{tail}}}}}" if tail else rf"\mathrm{{{name}}}"
    return Parameter(name, Family.METHOD, unit, None, symbol or name, latex)


def lookup(parameters, key: str) -> Parameter | None:
    """The parameter named `key` by its code name or its table symbol (d6, D6, alpha5, α5)."""
    key = key.strip()
    for p in parameters:
        if key in (p.name, p.symbol):
            return p
    return None


__all__ = ["FRAME_AXES", "Family", "OPTIONAL_FAMILIES", "PLACEMENT_FAMILIES", "Parameter", "Unit", "frame_parameter",
           "link_parameter", "lookup", "method_parameter", "unit_scales"]
