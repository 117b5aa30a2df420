"""Measurement methods, one module each, behind the interface in `base.py`.

A new method goes in its own module here and is added to `METHODS`.
"""
from __future__ import annotations

from ..errors import InputError
from .base import Method, Setup
from .closed_loop import ClosedLoop
from .fixed_point import FixedPoint
from .multi_point import MultiPoint
from .multi_rod import MultiRod
from .plane import Plane
from .pose import Pose
from .position import Position

METHODS: dict[str, Method] = {m.name: m for m in (Pose(), Position(), FixedPoint(), MultiPoint(), MultiRod(),
                                                  Plane(), ClosedLoop())}


def get_method(name: str) -> Method:
    if name not in METHODS:
        raise InputError(f"unknown method {name!r}; choose from {', '.join(METHODS)}", "--method")
    return METHODS[name]


__all__ = ["METHODS", "Method", "Setup", "get_method"]
