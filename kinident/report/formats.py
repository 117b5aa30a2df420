"""One registry of output formats per result type: every `--format` choice comes from here. The
writers' modules load when a result is rendered (a command imports only what it prints)."""
from __future__ import annotations

from importlib import import_module


def _writers(module: str, table: str, keys: tuple[str, ...]) -> dict:
    def writer(key):
        def write(result, **options):
            return getattr(import_module(f".{module}", __package__), table)[key](result, **options)
        return write
    return {k: writer(k) for k in keys}


def _one(module: str, name: str):
    def write(result, **options):
        return getattr(import_module(f".{module}", __package__), name)(result, **options)
    return write


TEXT = ("md", "csv", "json")
# result type's name -> {format: writer}; the first format is the default.
REGISTRY: dict[str, dict] = {
    "Analysis": {**_writers("analysis_report", "FORMATS", TEXT), "html": _one("html", "analysis_html")},
    "Selection": {**_writers("selection_report", "FORMATS", TEXT), "html": _one("html", "selection_html")},
    "Calibration": {**_writers("calibration_report", "CALIBRATION_FORMATS", TEXT),
                    "html": _one("calibration_html", "calibration_html")},
    "MonteCarlo": _writers("calibration_report", "MONTE_CARLO_FORMATS", TEXT),
    "Robot": _writers("robot_table", "FORMATS", TEXT),
    "RobotList": _writers("robot_table", "LIST_FORMATS", TEXT),
    "JacobianTable": _writers("jacobian_table", "FORMATS", TEXT),
    "SymbolicJacobian": _writers("jacobian_table", "SYMBOLIC_FORMATS", ("md", "json")),
}


def formats(kind: type) -> tuple[str, ...]:
    """The format names a result type can be written in (the first is the default)."""
    return tuple(REGISTRY[kind.__name__])


def render(result, fmt: str, **options) -> str:
    """`result` as text in format `fmt`; Markdown wrapped to tables.WIDTH columns. `options` go
    to the formats that take them (`per_pose` for a calibration's md and html)."""
    table = REGISTRY[type(result).__name__]
    if fmt not in table:
        raise ValueError(f"{type(result).__name__} has no format {fmt!r}; choose from {', '.join(table)}")
    text = table[fmt](result, **options)
    if fmt == "md":
        from .tables import wrap_markdown

        text = wrap_markdown(text)
    return text


__all__ = ["REGISTRY", "formats", "render"]
