"""The symbolic position-Jacobian report (`identify jacobian ROBOT --symbolic`)."""
from __future__ import annotations

from ..kinematics.symbolic import exact_value, is_angle, latex_names, symbolic_jacobian
from ..model import Robot
from .tables import WIDTH


def symbolic_report(robot: Robot, fmt: str = "md", names=None) -> str:
    """The symbolic position-Jacobian columns ∂p/∂(parameter), one block per active parameter.

    Nominal parameter values are substituted (exactly, see `exact_value`) and the joint
    variables q1..qn kept symbolic: each column is the derivative at the nominal geometry, as a
    function of the pose. Keeping all parameters symbolic makes the PUMA 560 columns pages long
    (and their simplification slow). `fmt`: "md" (Markdown with LaTeX displays) or "text"
    (sympy's str()). `names`: the columns (default `robot.parameter_names`).
    """
    import sympy

    if fmt not in ("md", "text"):
        raise ValueError(f"unknown format {fmt!r}; choose md or text")
    names = robot.parameter_names if names is None else tuple(names)
    J = symbolic_jacobian(robot, names, "position", nominal=True)
    qs = ", ".join(f"q{i}" for i in range(1, robot.n + 1))
    angles = [v for nm, v in zip(robot.all_parameter_names, robot.values) if is_angle(robot, nm)]
    angles += [s.const for s in robot.steps if s.constant and s.kind == "R"]  # a URDF chain's fixed turns
    round_angles = all(exact_value(v, True).is_zero or exact_value(v, True).has(sympy.pi) for v in angles)
    how = "exactly: lengths as fractions, angles as multiples of π" if round_angles else (
        "lengths as exact fractions, angles that are multiples of 15° as multiples of π, the sines "
        "and cosines of other constant angles as decimals, shown to 6 significant digits")
    J = J.applyfunc(lambda e: e.xreplace({f: sympy.Float(f, 6) for f in e.atoms(sympy.Float)}))
    lines: list[str] = []
    if fmt == "md":
        ln = latex_names(robot)
        lines += [f"# Symbolic position Jacobian: {robot.name}", "",
                  f"Substitution: the nominal parameter values of `{robot.name}` are substituted "
                  f"({how}); the joint variables {qs} stay symbolic (radians, or metres for "
                  "prismatic joints). Each column is ∂p/∂(parameter) at the nominal geometry, "
                  f"p the tool point in the base frame ({robot.convention}, SI units).", ""]
        for c, nm in enumerate(names):
            col = [sympy.latex(e, symbol_names=ln) for e in J[:, c]]
            rows = [_broken(e + (r" \\" if k < len(col) - 1 else ""), WIDTH) for k, e in enumerate(col)]
            lines += [f"## {robot.parameter(nm).symbol}", "", "$$",
                      f"\\frac{{\\partial p}}{{\\partial {robot.parameter(nm).latex}}} = \\begin{{bmatrix}}",
                      *rows, "\\end{bmatrix}", "$$", ""]
    else:
        lines += [f"Symbolic position Jacobian: {robot.name}",
                  f"Substitution: nominal parameter values substituted ({how}); joint variables "
                  f"{qs} symbolic. Columns dp/d(parameter) at the nominal geometry, rows x, y, z "
                  f"({robot.convention}, SI units).", ""]
        for c, nm in enumerate(names):
            col = J[:, c]
            lines.append(f"{robot.parameter(nm).symbol} ({nm}):")
            lines += [f"  {axis}: {sympy.sstr(e)}" for axis, e in zip("xyz", col)]
            lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def _broken(latex: str, width: int) -> str:
    """A LaTeX expression on lines of at most `width` characters, broken at spaces (TeX reads a
    line end as a space); a "+", "-" or "=" stays at the end of its line, so that no line of the
    display starts like a Markdown list (nor does a leading minus, which joins its term)."""
    units: list[str] = []
    for word in latex.split(" "):
        if units and word in ("+", "-", "="):
            units[-1] += " " + word
        elif word:
            units.append(word)
    if len(units) > 1 and units[0] == "-":  # a leading minus joins its term: "-\sin", not a list's "- "
        units[:2] = ["-" + units[1]]
    out, cur = [], ""
    for u in units:
        if cur and len(cur) + 1 + len(u) > width:
            out.append(cur)
            cur = u
        else:
            cur = f"{cur} {u}" if cur else u
    return "\n".join(out + [cur])

