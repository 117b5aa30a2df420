"""Null-space relations: what a dependent parameter is tied to, in words a user can check.

If column k is Σ b_j·column j (SI), the measurements see φ_j + b_j·φ_k for each partner j, so
those are the identifiable combinations: `d2 + d3`, `d5 + 0.1·alpha5`. A relation that ties
every length in proportion to its nominal value (after the dependencies found before it) is
the scale of the whole mechanism: "all lengths (scale)"; classify.py tests that. Coefficients
are shown exactly when they are a short rational (a Fraction with denominator ≤ 1000 matching
to 1e-9 relative), else to 4 significant digits.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

DROP = 1e-6  # partners whose scaled coefficient is below DROP·max are rounding, not relation


@dataclass
class Relation:
    partners: dict  # name -> SI coefficient b_j (column k = Σ b_j column j)
    kind: str  # "scale" or "linear"
    text: str  # with code names: "d2 + d3"
    symbols: str  # with the notes' names: "D2 + D3"

    def __str__(self) -> str:
        return self.text


def coefficient(x: float) -> str:
    f = Fraction(x).limit_denominator(1000)
    if abs(float(f) - x) <= 1e-9 * max(abs(x), 1e-12):
        if f.denominator == 1:
            return str(f.numerator)
        dec = float(f)
        return f"{dec:g}" if abs(float(f"{dec:g}") - dec) < 1e-12 else f"{f.numerator}/{f.denominator}"
    return f"{x:.4g}"


def _term(sign_coef: float, name: str) -> str:
    c = abs(sign_coef)
    op = "+" if sign_coef >= 0 else "−"
    return f" {op} {name}" if abs(c - 1) < 1e-9 else f" {op} {coefficient(c)}·{name}"


def significant(b: np.ndarray) -> np.ndarray:
    """Indices of the coefficients that are relation, not rounding."""
    return np.flatnonzero(np.abs(b) > DROP * max(np.abs(b).max(initial=0.0), 1e-300))


def make_relation(scaled, params, k: int, base: list[int], b: np.ndarray, is_scale: bool = False) -> Relation:
    """The relation of parameter `k` (index into `params`, the experiment's free parameter
    records) with its partners `base`, from coefficients `b` in scaled units."""
    keep = significant(b)
    partners = {params[base[i]].name: float(b[i] * scaled.col_scale[base[i]] / scaled.col_scale[k]) for i in keep}
    if is_scale:
        return Relation(partners, "scale", "all lengths (scale)", "all lengths (scale)")
    by_name = {p.name: p for p in params}
    me = params[k]
    text = ", ".join(f"{nm}{_term(c, me.name)}" for nm, c in partners.items())
    syms = ", ".join(f"{by_name[nm].symbol}{_term(c, me.symbol)}" for nm, c in partners.items())
    return Relation(partners, "linear", text, syms)
