"""Compiling a robot into parameter records, nominal values and elementary steps.

Each step is a rotation ('R') or translation ('P') along one local axis whose amount is one
parameter's value, plus gain·q for the step that carries a joint variable; a constant step
(param -1) has a fixed amount and no parameter (it turns a URDF joint's axis onto a local
axis and back). The order of the parameters is the reference tables' order (docs/reference-tables.md): all a, all d, all
alpha, all theta, then beta, gains, base and tool; a "urdf" robot has x, y, z, roll, pitch,
yaw, d (prismatic offsets), theta (revolute offsets), then gains, base and tool. The joint
compliances (the non-geometric family) come last: their step is the joint's own rotation,
which `stiff` points from.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .parameters import FRAME_AXES, PLACEMENT_FAMILIES, Family, Parameter, frame_parameter, link_parameter

X, Y, Z = 0, 1, 2


@dataclass(frozen=True)
class Step:
    """An elementary transform: rotation ('R') or translation ('P') along local `axis`.

    Its amount is values[param] (+ gain·q[joint] when it carries a joint variable, + the
    gravity deflection values[stiff]·τ(q) of a revolute joint: kinematics/fk.py), or `const`
    for a constant step (param -1: no parameter, never a Jacobian column).
    """

    kind: str
    axis: int
    param: int
    joint: int = -1
    gain: int = -1
    stiff: int = -1
    const: float = 0.0

    @property
    def constant(self) -> bool:
        return self.param < 0


@dataclass(frozen=True)
class Layout:
    parameters: tuple[Parameter, ...]
    values: np.ndarray
    steps: tuple[Step, ...]
    index: dict  # name -> position
    joint_param: tuple[int, ...]  # per joint: the parameter whose step carries q
    frame_slot: dict  # base/tool parameter name -> 0..5 (x, y, z, roll, pitch, yaw)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)


def axis_turn(axis) -> tuple[list[tuple[int, float]], int]:
    """Constant rotations C (a list of (local axis, angle)) and the local axis k with
    C·e_k = `axis` (a unit vector): a joint about `axis` is C·R_k(q)·C⁻¹. None for ±x, ±y,
    +z (one π turn for −x, −y, −z); Rz(φ)·Ry(ϑ) onto z for any other direction."""
    u = tuple(float(v) for v in axis)
    for k in range(3):
        rest = [u[m] for m in range(3) if m != k]
        if rest == [0.0, 0.0] and abs(u[k]) == 1.0:
            return ([] if u[k] > 0 else [((k + 1) % 3, math.pi)]), k
    return [(Z, math.atan2(u[1], u[0])), (Y, math.atan2(math.hypot(u[0], u[1]), u[2]))], Z


def compile_robot(robot) -> Layout:
    """Parameter records (table order), nominal values and the step sequence of `robot`."""
    if robot.convention == "urdf":
        return _compile_urdf(robot)
    dh = robot.convention == "dh"
    groups: dict[Family, list[tuple[Parameter, float]]] = {f: [] for f in (
        Family.A, Family.D, Family.ALPHA, Family.THETA, Family.BETA, Family.GAIN)}
    rec: list[dict[Family, Parameter]] = []
    for i, j in enumerate(robot.joints, start=1):
        r = i if dh else i - 1  # MDH/Hayati rows hold a_{i-1}, alpha_{i-1}, beta_{i-1}
        row = {Family.A: link_parameter(Family.A, r, i), Family.ALPHA: link_parameter(Family.ALPHA, r, i),
               Family.THETA: link_parameter(Family.THETA, i, i), Family.GAIN: link_parameter(Family.GAIN, i, i)}
        if j.beta is None:
            row[Family.D] = link_parameter(Family.D, i, i)
        else:
            row[Family.BETA] = link_parameter(Family.BETA, r, i)
        values = {Family.A: j.a, Family.D: j.d, Family.ALPHA: j.alpha, Family.THETA: j.theta,
                  Family.BETA: j.beta, Family.GAIN: j.gain}
        for fam, p in row.items():
            groups[fam].append((p, values[fam]))
        rec.append(row)
    params, values, at, frame_slot, tool_n, compliance, compliant = _records(robot, groups)
    P, R = _makers(at)
    steps: list[Step] = [P("base_x", X), P("base_y", Y), P("base_z", Z),
                         R("base_yaw", Z), R("base_pitch", Y), R("base_roll", X)]  # Txyz·Rz·Ry·Rx
    joint_param = []
    for i, (j, row) in enumerate(zip(robot.joints, rec), start=1):
        q, g = i - 1, at[row[Family.GAIN].name]
        revolute = j.type == "R"
        rot = R(row[Family.THETA].name, Z, q if revolute else -1, g if revolute else -1)
        if revolute and compliant:
            rot = Step("R", Z, rot.param, rot.joint, rot.gain, at[compliance[i].name])
        a, al = row[Family.A].name, row[Family.ALPHA].name
        if Family.D in row:
            tz = P(row[Family.D].name, Z, -1 if revolute else q, -1 if revolute else g)
        elif not revolute:  # checked before tz is needed as the joint's step
            raise ValueError(f"joint {i}: a Hayati row must be revolute")
        joint_param.append(rot.param if revolute else tz.param)
        if dh:  # Paul: Rz(θ)·Tz(d)·Tx(a)·Rx(α)
            steps += [rot, tz, P(a, X), R(al, X)]
        elif Family.D in row:  # Craig: Rx(α_{i-1})·Tx(a_{i-1})·Rz(θ_i)·Tz(d_i)
            steps += [R(al, X), P(a, X), rot, tz]
        else:  # Hayati row: Rx(α_{i-1})·Ry(β_{i-1})·Tx(a_{i-1})·Rz(θ_i), no d_i
            steps += [R(al, X), R(row[Family.BETA].name, Y), P(a, X), rot]
    steps += _tool_steps(P, R, tool_n)
    return Layout(params, values, tuple(steps), at, tuple(joint_param), frame_slot)


def _records(robot, groups):
    """Parameter records, nominal values, name -> index and frame slots: the link groups in
    order, then base and tool, then the revolute joints' compliances; also {joint: compliance
    record} and whether the gravity deflection acts (the family is on, or the robot gives a
    compliance; otherwise the records exist, for stable value vectors, but no step reads them)."""
    pv = [pv for g in groups.values() for pv in g]
    pv += [(frame_parameter(Family.BASE, ax), v) for ax, v in zip(FRAME_AXES, (*robot.base_xyz, *robot.base_rpy))]
    tool_n = 3 if robot.tool_rpy is None else 6
    pv += [(frame_parameter(Family.TOOL, ax), v)
           for ax, v in zip(FRAME_AXES[:tool_n], (*robot.tool_xyz, *(robot.tool_rpy or ())))]
    compliance = {i: link_parameter(Family.COMPLIANCE, i, i) for i, j in enumerate(robot.joints, start=1)
                  if j.type == "R"}
    pv += [(p, robot.joints[i - 1].compliance) for i, p in compliance.items()]
    compliant = Family.COMPLIANCE in robot.families or any(j.compliance for j in robot.joints)
    params = tuple(p for p, _ in pv)
    values = np.array([v for _, v in pv], dtype=float)
    at = {p.name: k for k, p in enumerate(params)}
    frame_slot = {frame_parameter(fam, ax).name: k for fam in (Family.BASE, Family.TOOL)
                  for k, ax in enumerate(FRAME_AXES)}
    return params, values, at, frame_slot, tool_n, compliance, compliant


def _makers(at):
    def P(name, axis, joint=-1, gain=-1):
        return Step("P", axis, at[name], joint, gain)

    def R(name, axis, joint=-1, gain=-1):
        return Step("R", axis, at[name], joint, gain)

    return P, R


def _tool_steps(P, R, tool_n: int) -> list[Step]:
    steps = [P("tool_x", X), P("tool_y", Y), P("tool_z", Z)]
    if tool_n == 6:
        steps += [R("tool_yaw", Z), R("tool_pitch", Y), R("tool_roll", X)]
    return steps


def _compile_urdf(robot) -> Layout:
    """A "urdf" robot: per joint Txyz·F·Rz(yaw)·Ry(pitch)·Rx(roll) (the URDF origin, F its
    constant rotation `frame_rpy`), then the joint's motion along its axis,
    C·R_k(q + θ)·C⁻¹ (or a translation), C constant."""
    fams = (*PLACEMENT_FAMILIES, Family.D, Family.THETA, Family.GAIN)
    groups: dict[Family, list[tuple[Parameter, float]]] = {f: [] for f in fams}
    for i, j in enumerate(robot.joints, start=1):
        offset = Family.THETA if j.type == "R" else Family.D
        for fam in (*PLACEMENT_FAMILIES, offset, Family.GAIN):
            groups[fam].append((link_parameter(fam, i, i), getattr(j, fam.value)))
    params, values, at, frame_slot, tool_n, compliance, compliant = _records(robot, groups)
    P, R = _makers(at)
    steps: list[Step] = [P("base_x", X), P("base_y", Y), P("base_z", Z),
                         R("base_yaw", Z), R("base_pitch", Y), R("base_roll", X)]
    joint_param = []
    for i, j in enumerate(robot.joints, start=1):
        roll0, pitch0, yaw0 = j.frame_rpy
        steps += [P(f"x{i}", X), P(f"y{i}", Y), P(f"z{i}", Z), Step("R", Z, -1, const=yaw0),
                  Step("R", Y, -1, const=pitch0), Step("R", X, -1, const=roll0),
                  R(f"yaw{i}", Z), R(f"pitch{i}", Y), R(f"roll{i}", X)]
        turn, k = axis_turn(j.axis)
        steps += [Step("R", ax, -1, const=ang) for ax, ang in turn]
        make = R if j.type == "R" else P
        move = make(f"{'theta' if j.type == 'R' else 'd'}{i}", k, i - 1, at[f"k{i}"])
        if j.type == "R" and compliant:
            move = Step("R", k, move.param, move.joint, move.gain, at[compliance[i].name])
        joint_param.append(move.param)
        steps.append(move)
        steps += [Step("R", ax, -1, const=-ang) for ax, ang in reversed(turn)]
    steps += _tool_steps(P, R, tool_n)
    return Layout(params, values, tuple(steps), at, tuple(joint_param), frame_slot)


__all__ = ["Layout", "Step", "axis_turn", "compile_robot"]
