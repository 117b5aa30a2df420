"""The numeric identification Jacobian at one pose (`identify jacobian ROBOT --q ...`) as
Markdown, CSV or JSON, and the symbolic columns as JSON.

Clean numbers: an entry below ZERO_TOL times its unit's scale is rounding, and is printed as
an exact 0 (never -0 or 6.1e-17). The scale keeps metres and radians apart: an entry of a
position row in an angle (or gain) column is in metres and is compared with ZERO_TOL·L (L the
robot's reach), a position row in a length column and a rotation row in an angle column are
dimensionless and are compared with ZERO_TOL, a rotation row in a length column (1/m) with
ZERO_TOL/L. ZERO_TOL = 1e-12: the columns are products of sines and cosines (order 1) and
lengths (order L), so their rounding is a few 1e-16·L; 1e-12 is 10⁴ times that, and a
picometre on a metre-sized arm is no geometry.

Naming: Markdown uses the table symbols (A0, α0), CSV and JSON the code names (a0, alpha0).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import Robot, Unit
from ..version import __version__
from .tables import json_text, markdown_table

ZERO_TOL = 1e-12
POSITION_ROWS = ("x", "y", "z")
ROTATION_ROWS = ("rx", "ry", "rz")


@dataclass(frozen=True, eq=False)
class JacobianTable:
    """The identification Jacobian of `robot` at joint values `q` (SI), rows x, y, z (and rx,
    ry, rz for measure "pose"), one column per active parameter."""

    robot: Robot
    q: np.ndarray
    measure: str
    J: np.ndarray

    @property
    def rows(self) -> tuple[str, ...]:
        return POSITION_ROWS + (ROTATION_ROWS if self.measure == "pose" else ())

    @property
    def cleaned(self) -> np.ndarray:
        """J with the entries below their tolerance set to exact zeros (and no -0)."""
        L = self.robot.reach
        row_len = np.array([r in POSITION_ROWS for r in self.rows])
        col_len = np.array([p.unit is Unit.LENGTH for p in self.robot.active_parameters])
        scale = np.power(L, row_len[:, None].astype(float) - col_len[None, :].astype(float))
        J = np.where(np.abs(self.J) <= ZERO_TOL * scale, 0.0, self.J)
        return J + 0.0  # -0.0 + 0.0 is +0.0


def _num(v: float, digits: int) -> str:
    return "0" if v == 0.0 else f"{v:.{digits}g}"


def to_markdown(t: JacobianTable) -> str:
    params = t.robot.active_parameters
    J = t.cleaned
    qs = ", ".join(_num(v, 6) for v in t.q)
    head = [f"# Identification Jacobian: {t.robot.name} ({t.robot.convention}), {t.measure}", "",
            f"At q = ({qs}) (rad, or m for prismatic joints). One row per parameter, its column of the "
            "Jacobian (so that a table of many parameters fits the page): the change of the tool point x, "
            "y, z (m)" + (" and of the tool frame's small rotation rx, ry, rz (rad)" if t.measure == "pose" else "")
            + f" per unit of the parameter, SI. Entries below {ZERO_TOL:g} of their unit's scale "
            "(L = the robot's reach for metres) are printed as 0.", ""]
    table = markdown_table(["parameter", *(f"∂{r}" for r in t.rows)],
                           [[p.symbol, *(_num(v, 6) for v in J[:, c])] for c, p in enumerate(params)])
    return "\n".join(head) + "\n" + table + "\n"


def to_csv(t: JacobianTable) -> str:
    J = t.cleaned
    names = [p.name for p in t.robot.active_parameters]
    out = ["row," + ",".join(names)] + [f"{r}," + ",".join(_num(v, 17) for v in J[k]) for k, r in enumerate(t.rows)]
    return "\n".join(out) + "\n"


def to_json(t: JacobianTable) -> str:
    J = t.cleaned
    doc = {"tool": "identify", "version": __version__, "robot": t.robot.name, "convention": t.robot.convention,
           "measure": t.measure,
           "q": [float(v) for v in t.q], "rows": list(t.rows),
           "parameters": [{"name": p.name, "symbol": p.symbol, "unit": p.unit.value}
                          for p in t.robot.active_parameters],
           "jacobian": [[float(v) for v in row] for row in J], "zero_tolerance": ZERO_TOL,
           "reach": t.robot.reach}
    return json_text(doc)


FORMATS = {"md": to_markdown, "csv": to_csv, "json": to_json}


@dataclass(frozen=True, eq=False)
class SymbolicJacobian:
    """The symbolic position-Jacobian columns of `robot` at its nominal geometry."""

    robot: Robot


def symbolic_markdown(s: SymbolicJacobian) -> str:
    from .symbolic import symbolic_report

    return symbolic_report(s.robot, fmt="md")


def symbolic_json(s: SymbolicJacobian) -> str:
    """Each column ∂p/∂(parameter) as sympy text and LaTeX, joint variables q1..qn symbolic."""
    import sympy

    from ..kinematics.symbolic import latex_names, symbolic_jacobian

    robot = s.robot
    names = robot.parameter_names
    J = symbolic_jacobian(robot, names, "position", nominal=True)
    ln = latex_names(robot)
    cols = []
    for c, nm in enumerate(names):
        p = robot.parameter(nm)
        cols.append({"name": nm, "symbol": p.symbol, "latex_symbol": p.latex,
                     "expr": [sympy.sstr(e) for e in J[:, c]],
                     "latex": [sympy.latex(e, symbol_names=ln) for e in J[:, c]]})
    doc = {"tool": "identify", "version": __version__, "robot": robot.name, "convention": robot.convention,
           "measure": "position", "rows": list(POSITION_ROWS),
           "joint_variables": [f"q{i}" for i in range(1, robot.n + 1)],
           "substitution": "nominal parameter values substituted exactly; joint variables symbolic (rad, or m)",
           "columns": cols}
    return json_text(doc)


SYMBOLIC_FORMATS = {"md": symbolic_markdown, "json": symbolic_json}

__all__ = ["FORMATS", "JacobianTable", "SYMBOLIC_FORMATS", "SymbolicJacobian", "ZERO_TOL"]
