"""Display names: the notes' A0, D1, α0, θ1 for the code's a0, d1, alpha0, theta1."""
from __future__ import annotations

_GREEK = {"alpha": "α", "theta": "θ", "beta": "β"}


def symbol(name: str) -> str:
    for word, letter in _GREEK.items():
        if name.startswith(word) and name[len(word):].isdigit():
            return letter + name[len(word):]
    if name[:1] in "adk" and name[1:].isdigit():
        return name[0].upper() + name[1:]
    return name
