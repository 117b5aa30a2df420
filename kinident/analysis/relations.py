"""Relations: what a dependent parameter is tied to, in words a user can check.

If column k is Σ b_j·column j (SI) over kept parameters j, the measurements see φ_j + b_j·φ_k
for each partner j, so those are the identifiable combinations: `d2 + d3`, `d5 + 0.1·alpha5`.

Scale. A relation whose partners' coefficients are proportional to their nominal lengths
(b_j = −c·φ_j, every partner a length, at least two of them) says that a change of φ_k is the
same as a common scaling of those lengths: the lengths enter the equations linearly. With a
single partner the proportion is trivial, so it must also hold with k's own nominal
(b = −φ_j/φ_k), else the relation is a duplicate (d2 + d3), not a scale. Partners that carry a
duplicate (d2 stands for d2 + d3 once d3 is found parallel to it) are compared with their
effective nominal (φ_d2 + φ_d3). The scale is of "all lengths" when the scaled set is every
free length of nonzero nominal, else of that subset (the SCARA's a1, a2, a4 when its vertical
rod is the only known length: no vertical length fixes a horizontal scale).
Proportional means equal to SCALE_RTOL = 1e-6 relative: nominal values given to 4–5 digits in a
file still match their own coefficients to rounding (~1e-12); a coincidence at 1e-6 is not a
scale.

Coefficients are shown exactly when they are a short rational (a Fraction with denominator
≤ 1000 matching to 1e-9 relative), else to 4 significant digits.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from .status import RelationKind

SCALE_RTOL = 1e-6


@dataclass
class Relation:
    partners: dict  # name -> SI coefficient b_j (column k = Σ b_j column j)
    kind: RelationKind
    text: str  # with code names: "d2 + d3"
    symbols: str  # with the table's names: "D2 + D3"
    scaled: tuple = field(default=())  # for a scale: the lengths scaled together (code names)
    scaled_symbols: tuple = field(default=())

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


def combination(terms: list[tuple[str, float]]) -> str:
    """'D1 + D2 − D3 − D4' from (name, coefficient) pairs, the first coefficient shown as is."""
    (first, c0), rest = terms[0], terms[1:]
    head = first if abs(c0 - 1) < 1e-9 else ("−" + first if abs(c0 + 1) < 1e-9 else f"{coefficient(c0)}·{first}")
    return head + "".join(_term(c, nm) for nm, c in rest)


def scale_of(setup, F, R, v: np.ndarray, earlier: list[np.ndarray], tol: float):
    """The lengths a relation scales together (code names), or None. `v`: the relation as a
    null vector in scaled coordinates (v_k = 1, v_j = −b_j); `earlier`: the null vectors found
    before it, which give the effective nominal of a partner that carries a duplicate."""
    params = list(setup.free)
    nominal = setup.model.values
    phi = np.array([nominal[setup.model.index(p.name)] for p in params])
    is_len = np.array([p.is_length for p in params])
    k = int(np.flatnonzero(v == 1.0)[0]) if np.any(v == 1.0) else None
    if k is None or not is_len[k]:
        return None
    partners = [j for j in np.flatnonzero(v) if j != k]
    if not partners or not all(is_len[j] for j in partners):
        return None
    b_si = -v[partners] * F.col_scale[partners] / F.col_scale[k]
    for eff, carried in ((phi, {}), _effective(phi, is_len, earlier, F)):
        ref = eff[partners]
        if np.any(ref == 0.0):
            continue
        c = b_si / ref
        if len(partners) == 1:  # a single partner is a scale only with k's own nominal in it
            if phi[k] == 0.0:
                continue
            c = np.r_[c, -1.0 / phi[k]]
        if c[0] != 0.0 and np.all(np.abs(c - c[0]) <= SCALE_RTOL * abs(c[0])):
            scaled = set(partners) | {k}
            for j in partners:
                scaled |= carried.get(j, set())
            return [params[j].name for j in sorted(scaled) if phi[j] != 0.0 or j == k]
    return None


def _effective(phi, is_len, earlier, F):
    """Nominal lengths with each earlier dependent length carried by its partners
    (col_k = Σ b_j col_j, so scaling φ_k moves the measurements like b_j·φ_k on each j)."""
    eff = phi.copy()
    carried: dict[int, set] = {}
    for n in earlier:
        kk = int(np.flatnonzero(n == 1.0)[0])
        if not is_len[kk] or phi[kk] == 0.0:
            continue
        for j in np.flatnonzero(n):
            if j != kk:
                eff[j] += -n[j] * F.col_scale[j] / F.col_scale[kk] * phi[kk]
                carried.setdefault(j, set()).add(kk)
    return eff, carried


def is_full_scale(setup, names: list[str]) -> bool:
    """Every free length of nonzero nominal is in `names`."""
    nominal = setup.model.nominal()
    lengths = {p.name for p in setup.free if p.is_length and nominal[p.name] != 0.0}
    return lengths <= set(names)


def make_relation(F, params, k: int, partners: list[int], b: np.ndarray, scaled=None, full=False) -> Relation:
    """The relation of parameter `k` (index into `params`, the experiment's free parameter
    records) with its kept `partners`, from coefficients `b` in scaled units."""
    coef = {params[j].name: float(bj * F.col_scale[j] / F.col_scale[k]) for j, bj in zip(partners, b)}
    by_name = {p.name: p for p in params}
    me = params[k]
    text = ", ".join(f"{nm}{_term(c, me.name)}" for nm, c in coef.items())
    syms = ", ".join(f"{by_name[nm].symbol}{_term(c, me.symbol)}" for nm, c in coef.items())
    if scaled:
        sym = tuple(by_name[nm].symbol for nm in scaled)
        if full:
            return Relation(coef, RelationKind.SCALE, "all lengths (scale)", "all lengths (scale)", tuple(scaled), sym)
        return Relation(coef, RelationKind.PARTIAL_SCALE, f"scale of {', '.join(scaled)}", f"scale of {', '.join(sym)}",
                        tuple(scaled), sym)
    return Relation(coef, RelationKind.LINEAR, text, syms)


__all__ = ["Relation", "SCALE_RTOL", "coefficient", "combination", "is_full_scale", "make_relation", "scale_of"]
