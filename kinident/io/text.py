"""Text for outputs that cannot take Unicode: the ASCII spelling of the tool's characters.

The marks follow `kinident.analysis.Status.ascii_mark` (o * @ x # =); Greek letters are
spelled out (α0 -> alpha0, the code names), mathematical signs get their usual ASCII forms.
Markdown tables are re-aligned after the change of widths. JSON stays JSON: its non-ASCII
characters become \\u escapes, so that the data are unchanged.

The terminal is not an input channel: `printable` escapes the control characters a name or a
path may carry (ESC, BEL, the other C0 and C1 controls, DEL, the bidirectional overrides) before
anything reaches a terminal.
"""
from __future__ import annotations

import codecs
import json
import re
from enum import Enum

import numpy as np

MARKS = "○●◎×"
ASCII = {
    "○": "o", "●": "*", "◎": "@", "×": "x",
    "α": "alpha", "β": "beta", "γ": "gamma", "δ": "delta", "Δ": "Delta", "ε": "eps", "θ": "theta",
    "λ": "lambda", "μ": "u", "µ": "u", "ν": "nu", "π": "pi", "ρ": "rho", "σ": "sigma", "Σ": "Sum", "τ": "tau",
    "φ": "phi", "ϕ": "phi", "ψ": "psi", "ω": "omega", "Ω": "Omega", "η": "eta", "κ": "kappa",
    "−": "-", "–": "-", "—": "--", "·": "*", "≈": "~", "≤": "<=", "≥": ">=", "≠": "!=", "±": "+/-",
    "∞": "inf", "√": "sqrt", "∂": "d", "∈": " in ", "→": "->", "←": "<-", "↔": "<->", "⇒": "=>",
    "…": "...", "‖": "||", "°": " deg", "’": "'", "‘": "'", "“": '"', "”": '"', "ᵀ": "^T",
    "²": "^2", "³": "^3", "¹": "^1", "⁻": "^-", "⁰": "0", "⁴": "4", "⁵": "5", "⁶": "6", "⁷": "7", "⁸": "8",
    "⁹": "9", "₀": "_0", "₁": "_1", "₂": "_2", "₃": "_3", "₄": "_4", "₅": "_5", "₆": "_6", "₇": "_7",
    "₈": "_8", "₉": "_9", "ᵢ": "_i", "ₙ": "_n", "\u00a0": " ", "\ufeff": "",
}
# C0 controls but newline and tab, DEL, C1 controls, line/paragraph separators, bidi embeddings,
# overrides and isolates (they reorder what the terminal shows).
_CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u2028\u2029\u202a-\u202e\u2066-\u2069]")
_CONTROL_LINE = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029\u202a-\u202e\u2066-\u2069]")
_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}
_TABLE_LINE = re.compile(r"^\|.*\|\s*$")
_CELL_SPLIT = re.compile(r"(?<!\\)\|")


def encodable(text: str, encoding: str) -> bool:
    try:
        codecs.encode(text, encoding)
        return True
    except (UnicodeEncodeError, LookupError):
        return False


def _char(c: str, keep: str | None) -> str:
    if ord(c) < 128 or (keep is not None and encodable(c, keep)):
        return c
    return ASCII.get(c, "?")


def to_ascii(text: str, keep: str | None = None) -> str:
    """`text` in ASCII (or, with `keep`, only the characters that encoding cannot take are
    changed); Markdown tables are re-aligned where their cells changed width."""
    if text.isascii():
        return text
    lines = text.split("\n")
    out = ["".join(_char(c, keep) for c in line.replace("(°)", "(deg)")) for line in lines]
    k = 0
    while k < len(out):
        if not _TABLE_LINE.match(out[k]):
            k += 1
            continue
        end = k
        while end < len(out) and _TABLE_LINE.match(out[end]):
            end += 1
        if out[k:end] != lines[k:end]:
            out[k:end] = _realign(out[k:end])
        k = end
    return "\n".join(out)


def plain(x):
    """Settings, options and defaults as plain JSON values: tuples and arrays as lists, numpy
    numbers as Python numbers, mappings with text keys."""
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return plain(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, Enum):
        return x.value
    return x


def _realign(rows: list[str]) -> list[str]:
    cells = [[c.strip() for c in _CELL_SPLIT.split(r.strip())[1:-1]] for r in rows]
    width = max(len(r) for r in cells)
    cells = [r + [""] * (width - len(r)) for r in cells]
    rule = [all(set(c) <= set("-:") and c for c in r) for r in cells]
    w = [max([len(r[j]) for r, is_rule in zip(cells, rule) if not is_rule] + [3]) for j in range(width)]
    out = []
    for r, is_rule in zip(cells, rule):
        if is_rule:
            out.append("|" + "|".join("-" * (w[j] + 2) for j in range(width)) + "|")
        else:
            out.append("| " + " | ".join(r[j].ljust(w[j]) for j in range(width)) + " |")
    return out


def _escape(m: re.Match) -> str:
    c = m.group()
    return _NAMED.get(c) or f"\\u{ord(c):04x}"


def printable(text: str, lines: bool = True) -> str:
    """`text` with its control characters escaped (ESC -> \\u001b, CR -> \\r): what a terminal
    shows, and nothing it obeys. `lines`: keep newlines and tabs (a report); else the text
    stays on one line (an error message, a file name with a newline). The escapes are JSON's,
    so JSON text stays JSON with the same data."""
    pattern = _CONTROL if lines else _CONTROL_LINE
    return pattern.sub(_escape, text) if pattern.search(text) else text


def ascii_json(text: str) -> str:
    """JSON text with every non-ASCII character as a \\u escape (the same data)."""
    if text.isascii():
        return text
    return json.dumps(json.loads(text), indent=2, ensure_ascii=True) + "\n"


def and_more(shown, total: int) -> str:
    """"a, b, c and 12 more": the names `shown` (the first of `total`) and how many are left out
    (every message that lists only the first few of many)."""
    shown = list(shown)
    left = total - len(shown)
    return ", ".join(shown) + (f" and {left:,} more" if left > 0 else "")


__all__ = ["ASCII", "MARKS", "and_more", "ascii_json", "encodable", "plain", "printable", "to_ascii"]
