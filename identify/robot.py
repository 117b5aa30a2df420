"""The robot model: joints in DH, modified DH (Craig) or Hayati form, plus base and tool.

Everything here is SI (metres, radians). A robot is compiled into a flat sequence of
elementary transforms ("steps"), each a rotation or translation about one local axis and each
owning one parameter; kinematics and Jacobians walk that sequence, so every convention and
every parameter family is handled by the same code.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

CONVENTIONS = ("dh", "mdh", "hayati")
X, Y, Z = 0, 1, 2


@dataclass(frozen=True)
class Joint:
    """One link/joint row. For MDH/Hayati `a`, `alpha` (and `beta`) are a_{i-1}, alpha_{i-1}.

    `beta` is not None only for a Hayati row, which then has no `d` parameter.
    `passive` marks an unsensed joint (a hinge closing a loop): its angle is computed.
    """

    type: str = "R"
    a: float = 0.0
    d: float = 0.0
    alpha: float = 0.0
    theta: float = 0.0
    beta: float | None = None
    limits: tuple[float, float] | None = None
    passive: bool = False


@dataclass(frozen=True)
class Step:
    """An elementary transform: rotation ('R') or translation ('P') along local `axis`.

    Its amount is values[param] (+ gain·q[joint] when it carries a joint variable).
    """

    kind: str
    axis: int
    param: int
    joint: int = -1
    gain: int = -1


BASE_NAMES = ("base_x", "base_y", "base_z", "base_roll", "base_pitch", "base_yaw")
TOOL_NAMES = ("tool_x", "tool_y", "tool_z", "tool_roll", "tool_pitch", "tool_yaw")


@dataclass(frozen=True)
class Robot:
    """A serial robot. `families` switches on parameter families beyond the standard 4 per joint:
    any of "gains" (θ = k·q + offset), "base" (6) and "tool" (3 for a point, 6 for a frame).
    """

    name: str
    convention: str
    joints: tuple[Joint, ...]
    base_xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    base_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tool_xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tool_rpy: tuple[float, float, float] | None = None  # None: the tool is a point
    families: frozenset[str] = frozenset()
    closed: bool = False  # the tool frame closes a loop on the base frame (e.g. a four-bar)
    source: str = ""
    configurations: dict = field(default_factory=dict, compare=False, hash=False)

    # -- sizes and names -------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of joints (degrees of freedom, passive ones included)."""
        return len(self.joints)

    @property
    def dof(self) -> int:
        return self.n

    def _idx(self, i: int) -> int:
        """Row index as printed in names: MDH/Hayati rows use i-1 for a and alpha."""
        return i if self.convention == "dh" else i - 1

    @cached_property
    def _layout(self) -> tuple[tuple[str, ...], np.ndarray, tuple[Step, ...]]:
        return _compile(self)

    @property
    def all_parameter_names(self) -> tuple[str, ...]:
        """Every parameter the model has, active or not, in table order."""
        return self._layout[0]

    @property
    def values(self) -> np.ndarray:
        """Nominal values of `all_parameter_names` (SI)."""
        return self._layout[1].copy()

    @property
    def steps(self) -> tuple[Step, ...]:
        return self._layout[2]

    @cached_property
    def parameter_names(self) -> tuple[str, ...]:
        """Active parameters in the notes' table order: a, d, alpha, theta, beta, gains,
        base, tool."""
        return tuple(nm for nm in self.all_parameter_names if _family(nm) in self.families | {"geometry"})

    @cached_property
    def parameter_index(self) -> np.ndarray:
        """Positions of `parameter_names` inside `all_parameter_names`."""
        pos = {nm: k for k, nm in enumerate(self.all_parameter_names)}
        return np.array([pos[nm] for nm in self.parameter_names], dtype=int)

    def nominal(self) -> dict[str, float]:
        return dict(zip(self.all_parameter_names, self._layout[1].tolist()))

    def is_length(self, name: str) -> bool:
        """True for parameters measured in metres (everything else is an angle or a gain)."""
        return name[0] in "ad" and not name.startswith("alpha") or name in BASE_NAMES[:3] or name in TOOL_NAMES[:3]

    @property
    def limits(self) -> np.ndarray:
        """(n, 2) joint limits in SI; ±π (revolute) or ±reach (prismatic) where none given."""
        out = np.empty((self.n, 2))
        for i, j in enumerate(self.joints):
            if j.limits is not None:
                out[i] = j.limits
            elif j.type == "R":
                out[i] = (-np.pi, np.pi)
            else:
                out[i] = (-self.reach, self.reach)
        return out

    @cached_property
    def reach(self) -> float:
        """Characteristic length: the sum of |a| and |d| over rows and tool (an upper bound on
        the distance from the first axis to the tip). Used to scale angles against lengths."""
        total = sum(abs(j.a) + abs(j.d) for j in self.joints) + float(np.linalg.norm(self.tool_xyz))
        return total if total > 0 else 1.0

    # -- derived robots --------------------------------------------------------------
    def with_families(self, *names: str) -> "Robot":
        """A copy with these families switched on (in addition to the standard set)."""
        bad = set(names) - {"gains", "base", "tool"}
        if bad:
            raise ValueError(f"unknown parameter family {sorted(bad)}")
        return replace(self, families=self.families | frozenset(names))

    def with_values(self, values: dict[str, float]) -> "Robot":
        """A copy with some parameters changed (by name, SI)."""
        return _set_values(self, values)

    # -- kinematics (thin wrappers so that the API reads robot.fk(Q)) -----------------
    def fk(self, Q, values: np.ndarray | None = None) -> np.ndarray:
        """Forward kinematics, batched: Q (N, n) or (n,) -> (N, 4, 4) base-to-tool."""
        from .kinematics import fk

        return fk(self, Q, values)


def _family(name: str) -> str:
    if name.startswith("base_"):
        return "base"
    if name.startswith("tool_"):
        return "tool"
    if name[0] == "k" and name[1:].isdigit():
        return "gains"
    return "geometry"


def _compile(robot: Robot):
    """Build names (table order), nominal values and the step sequence."""
    if robot.convention not in CONVENTIONS:
        raise ValueError(f"unknown convention {robot.convention!r}")
    groups: dict[str, list[tuple[str, float]]] = {k: [] for k in ("a", "d", "alpha", "theta", "beta", "k")}
    for i, j in enumerate(robot.joints, start=1):
        r = robot._idx(i)
        groups["a"].append((f"a{r}", j.a))
        if j.beta is None:
            groups["d"].append((f"d{i}", j.d))
        groups["alpha"].append((f"alpha{r}", j.alpha))
        groups["theta"].append((f"theta{i}", j.theta))
        if j.beta is not None:
            groups["beta"].append((f"beta{r}", j.beta))
        groups["k"].append((f"k{i}", 1.0))
    names_vals = [nv for g in groups.values() for nv in g]
    names_vals += list(zip(BASE_NAMES, (*robot.base_xyz, *robot.base_rpy)))
    tool_n = 3 if robot.tool_rpy is None else 6
    names_vals += list(zip(TOOL_NAMES[:tool_n], (*robot.tool_xyz, *(robot.tool_rpy or ())) ))
    names = tuple(nv[0] for nv in names_vals)
    values = np.array([nv[1] for nv in names_vals], dtype=float)
    at = {nm: k for k, nm in enumerate(names)}

    steps: list[Step] = []
    # URDF convention: T = Txyz · Rz(yaw) · Ry(pitch) · Rx(roll).
    steps += [Step("P", X, at["base_x"]), Step("P", Y, at["base_y"]), Step("P", Z, at["base_z"]),
              Step("R", Z, at["base_yaw"]), Step("R", Y, at["base_pitch"]), Step("R", X, at["base_roll"])]
    for i, j in enumerate(robot.joints, start=1):
        r = robot._idx(i)
        q, g = i - 1, at[f"k{i}"]
        rot = Step("R", Z, at[f"theta{i}"], q if j.type == "R" else -1, g if j.type == "R" else -1)
        if robot.convention == "dh":  # Paul: Rz(θ)·Tz(d)·Tx(a)·Rx(α)
            tz = Step("P", Z, at[f"d{i}"], q if j.type == "P" else -1, g if j.type == "P" else -1)
            steps += [rot, tz, Step("P", X, at[f"a{r}"]), Step("R", X, at[f"alpha{r}"])]
        elif j.beta is None:  # Craig: Rx(α_{i-1})·Tx(a_{i-1})·Rz(θ_i)·Tz(d_i)
            tz = Step("P", Z, at[f"d{i}"], q if j.type == "P" else -1, g if j.type == "P" else -1)
            steps += [Step("R", X, at[f"alpha{r}"]), Step("P", X, at[f"a{r}"]), rot, tz]
        else:  # Hayati row: Rx(α_{i-1})·Ry(β_{i-1})·Tx(a_{i-1})·Rz(θ_i), no d_i
            if j.type != "R":
                raise ValueError(f"joint {i}: a Hayati row must be revolute")
            steps += [Step("R", X, at[f"alpha{r}"]), Step("R", Y, at[f"beta{r}"]),
                      Step("P", X, at[f"a{r}"]), rot]
    steps += [Step("P", X, at["tool_x"]), Step("P", Y, at["tool_y"]), Step("P", Z, at["tool_z"])]
    if tool_n == 6:
        steps += [Step("R", Z, at["tool_yaw"]), Step("R", Y, at["tool_pitch"]), Step("R", X, at["tool_roll"])]
    return names, values, tuple(steps)


def _set_values(robot: Robot, values: dict[str, float]) -> Robot:
    names = set(robot.all_parameter_names)
    unknown = set(values) - names
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)}")
    joints = list(robot.joints)
    for i, j in enumerate(joints, start=1):
        r = robot._idx(i)
        kw = {}
        for fam, key in (("a", f"a{r}"), ("d", f"d{i}"), ("alpha", f"alpha{r}"), ("theta", f"theta{i}"),
                         ("beta", f"beta{r}")):
            if key in values:
                kw[fam] = float(values[key])
        if kw:
            joints[i - 1] = replace(j, **kw)
    if any(f"k{i}" in values and values[f"k{i}"] != 1.0 for i in range(1, robot.n + 1)):
        raise ValueError("gains are kinematic unknowns with nominal 1; pass them to fk() as values")
    bx = [values.get(nm, v) for nm, v in zip(BASE_NAMES, (*robot.base_xyz, *robot.base_rpy))]
    tx = [values.get(nm, v) for nm, v in zip(TOOL_NAMES, (*robot.tool_xyz, *(robot.tool_rpy or (0, 0, 0))))]
    return replace(robot, joints=tuple(joints), base_xyz=tuple(bx[:3]), base_rpy=tuple(bx[3:]),
                   tool_xyz=tuple(tx[:3]), tool_rpy=None if robot.tool_rpy is None else tuple(tx[3:]))
