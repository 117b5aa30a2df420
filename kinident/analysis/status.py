"""Statuses and causes as types. The mark follows from the status; it is not stored beside it."""
from __future__ import annotations

from enum import Enum


class Status(Enum):
    """A parameter's status in the incremental table (the reference tables' marks)."""

    IDENTIFIABLE = "identifiable"
    WEAK = "weak"  # dependent at first order, not exactly: converges, not completely calibrated
    COMBINATION = "combination"  # an exact dependency: only a combination is identifiable
    UNIDENTIFIABLE = "unidentifiable"
    COMPUTED = "computed"  # computed by the method (a passive joint's angle)
    KNOWN = "known"  # given by the user (--fix) or by the method (a rod): not an unknown

    @property
    def mark(self) -> str:
        return _MARKS[self]

    @property
    def ascii_mark(self) -> str:
        return _ASCII[self]


_MARKS = {Status.IDENTIFIABLE: "○", Status.WEAK: "●", Status.COMBINATION: "◎", Status.UNIDENTIFIABLE: "×",
          Status.COMPUTED: "#", Status.KNOWN: "="}
_ASCII = {Status.IDENTIFIABLE: "o", Status.WEAK: "*", Status.COMBINATION: "@", Status.UNIDENTIFIABLE: "x",
          Status.COMPUTED: "#", Status.KNOWN: "="}


class Cause(Enum):
    """Why a parameter is not identifiable (the reference tables' six causes and their kin)."""

    LINEAR_ENTRY = "linear-entry"  # lengths enter linearly: the geometry can be scaled
    PARALLEL_AXIS = "parallel-axis"  # translations along parallel consecutive joint axes
    FOUR_BAR = "four-bar"  # link axes that stay parallel in every pose of a closed loop
    IMMOBILITY = "immobility"  # next to a joint that does not move in these poses
    EXCITATION = "excitation"  # these poses do not excite it; well-spread poses would
    ABSORBED = "absorbed"  # taken up entirely by the method's own unknowns (the point, the plane)
    NO_EFFECT = "no-effect"  # no effect on the measurement at any order
    SECOND_ORDER = "second-order"  # the ● case: dependent at first order only
    REDUNDANT = "redundant"  # an exact duplicate none of the above explains


class FiniteMoves(Enum):
    """The finite-move check's answer (question 2, finite.py): can another parameter set
    reproduce the measurements exactly once the parameter is moved by a finite amount?"""

    IDENTIFIED = "identified"  # every refit stays clearly above the rounding floor
    ABSORBED = "absorbed"  # a refit reaches the floor: the others take up the move exactly
    UNDECIDED = "undecided"  # neither, or a refit stopped at its iteration limit


class RelationKind(Enum):
    """What a first-order relation says (relations.py)."""

    LINEAR = "linear"  # column k = Σ b_j column j over kept parameters
    SCALE = "scale"  # a common scale of all lengths
    PARTIAL_SCALE = "partial-scale"  # a common scale of a subset of the lengths

    @property
    def is_scale(self) -> bool:
        return self is not RelationKind.LINEAR


__all__ = ["Cause", "FiniteMoves", "RelationKind", "Status"]
