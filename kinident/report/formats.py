"""One registry of output formats per result type: every `--format` choice comes from here."""
from __future__ import annotations

from ..analysis import Analysis
from ..design import Selection
from ..estimation import Calibration, MonteCarlo
from ..model import Robot
from .tables import wrap_markdown
from . import analysis_report, calibration_html, calibration_report, html, jacobian_table, robot_table, selection_report

REGISTRY: dict[type, dict] = {
    Analysis: {**analysis_report.FORMATS, "html": html.analysis_html},
    Selection: {**selection_report.FORMATS, "html": html.selection_html},
    Calibration: {**calibration_report.CALIBRATION_FORMATS, "html": calibration_html.calibration_html},
    MonteCarlo: calibration_report.MONTE_CARLO_FORMATS,
    Robot: robot_table.FORMATS,
    robot_table.RobotList: robot_table.LIST_FORMATS,
    jacobian_table.JacobianTable: jacobian_table.FORMATS,
    jacobian_table.SymbolicJacobian: jacobian_table.SYMBOLIC_FORMATS,
}


def formats(kind: type) -> tuple[str, ...]:
    """The format names a result type can be written in (the first is the default)."""
    return tuple(REGISTRY[kind])


def render(result, fmt: str, **options) -> str:
    """`result` as text in format `fmt`; Markdown wrapped to tables.WIDTH columns. `options` go
    to the formats that take them (`per_pose` for a calibration's md and html)."""
    table = REGISTRY[type(result)]
    if fmt not in table:
        raise ValueError(f"{type(result).__name__} has no format {fmt!r}; choose from {', '.join(table)}")
    text = table[fmt](result, **options)
    return wrap_markdown(text) if fmt == "md" else text


__all__ = ["REGISTRY", "formats", "render"]
