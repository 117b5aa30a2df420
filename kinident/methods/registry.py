"""The measurement methods by name, and building a method's options from what a user gave.

A new method goes in its own module and is added to `METHODS` here.
"""
from __future__ import annotations

from collections.abc import Mapping

from ..errors import InputError
from .base import Method
from .closed_loop import ClosedLoop
from .fixed_point import FixedPoint
from .multi_point import MultiPoint
from .multi_rod import MultiRod
from .options import Options, cli_name
from .plane import Plane
from .pose import Pose
from .position import Position

METHODS: dict[str, Method] = {m.name: m for m in (Pose(), Position(), FixedPoint(), MultiPoint(), MultiRod(),
                                                  Plane(), ClosedLoop())}


def get_method(name) -> Method:
    if isinstance(name, Method):
        return name
    if name not in METHODS:
        raise InputError(f"unknown method {name!r}; choose from {', '.join(METHODS)}", "--method")
    return METHODS[name]


def methods_using(option: str) -> list[str]:
    """The methods that take option `option` (by field name)."""
    return [m.name for m in METHODS.values() if option in m.Options.names()]


def build_options(method: Method, given) -> Options:
    """The method's options from a mapping {name: value} (text or numbers), an options
    instance, or None. An option the method does not use is an error naming the option and
    the methods that use it."""
    if isinstance(given, method.Options):
        return given
    if isinstance(given, Options):
        raise InputError(f"{type(given).__name__} are not options of the {method.name} method", "options")
    if given is None:
        given = {}
    if not isinstance(given, Mapping):
        raise InputError(f"expected a mapping of option names to values, got {type(given).__name__}", "options")
    values = {str(k).replace("-", "_"): v for k, v in given.items() if v is not None}
    for key in values:
        if key not in method.Options.names():
            users = methods_using(key)
            also = f"; it is an option of {', '.join(users)}" if users else "; no method has this option"
            raise InputError(f"not used by the {method.name} method{also}", cli_name(key))
    return method.Options(**values)


__all__ = ["METHODS", "build_options", "get_method", "methods_using"]
