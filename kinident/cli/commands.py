"""Sub-commands. Each `add_*` registers a parser whose `run` does the work. A command's module
(and what it imports) is loaded only when that command is registered: `identify analyze` loads
the analysis, not the calibration (kinident/cli/__init__.py registers the one named)."""
from __future__ import annotations

from importlib import import_module

# command -> (module, its add_* function), in the order `identify --help` lists them
COMMANDS = {"robots": ("robots", "add_robots"), "show": ("robots", "add_show"),
            "jacobian": ("jacobian_cmd", "add_jacobian"), "analyze": ("analyze_cmd", "add_analyze"),
            "poses": ("poses_cmd", "add_poses"), "calibrate": ("calibrate_cmd", "add_calibrate"),
            "simulate": ("simulate_cmd", "add_simulate"), "convert": ("convert_cmd", "add_convert")}


def registrations(names=None) -> list:
    """The add_* functions of the commands `names` (default all)."""
    return [getattr(import_module(f".{COMMANDS[nm][0]}", __package__), COMMANDS[nm][1])
            for nm in (names if names is not None else COMMANDS)]

