"""Closed-form starting values for what the nominal robot does not give: the method's unknowns
and the frames the measurement introduces. Never hard-coded defaults:

- touched points (fixed-point, multi-point, multi-rod): the mean of the nominal tips per group;
- the plane: fitted through the nominal tips (SVD); the plane's parameters are re-anchored at
  the fitted normal, so the fit starts at u = v = 0;
- the base (tracker) frame with --base free: a point-set registration (Kabsch/Horn, SVD) of the
  nominal tool points onto the measured ones;
- the marker with --tool free: linear least squares for the point on the flange, given the base
  (alternated with the registration when both are free);
- the door hinge: the hinge axis as the mean of the nominal handle axes and origins, which sets
  the placement row (α0, a0, θ1, d1).
Each start is a reasoned guess for the iteration; the fit decides.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..kinematics import fk, tool_pose
from ..methods import Points, Poses
from ..methods.closed_loop import ClosedLoop
from ..methods.contact import PointContact
from ..methods.plane import Plane
from ..model import Family, frame_matrix, rpy_from_rotation

ROUNDS = 3  # registration / tool alternations: each halves the coupling error at least


def kabsch(P: np.ndarray, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """R, t minimising Σ‖R·p + t − q‖² (proper rotation, det R = +1)."""
    cp, cq = P.mean(axis=0), Q.mean(axis=0)
    U, _, Vt = np.linalg.svd((P - cp).T @ (Q - cq))
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T)) or 1.0])
    R = Vt.T @ D @ U.T
    return R, cq - R @ cp


def _set_frame(exp, values: np.ndarray, family: Family, T: np.ndarray) -> np.ndarray:
    v = values.copy()
    xyz, rpy = T[:3, 3], rpy_from_rotation(T[:3, :3])
    for k, axis in enumerate(("x", "y", "z", "roll", "pitch", "yaw")):
        name = f"{family.value}_{axis}"
        if name in exp.model.all_parameter_names:
            v[exp.model.index(name)] = (xyz[k] if k < 3 else rpy[k - 3])
    return v


def _frame(exp, values: np.ndarray, family: Family) -> np.ndarray:
    get = {p.name: values[k] for k, p in enumerate(exp.model.parameters) if p.family is family}
    rot = None if f"{family.value}_roll" not in get else [get[f"{family.value}_{a}"] for a in ("roll", "pitch", "yaw")]
    return frame_matrix([get[f"{family.value}_{a}"] for a in "xyz"], rot)


def _free(exp, family: Family) -> bool:
    return any(p.family is family for p in exp.free)


def start(exp, obs):
    """(experiment, model values, method unknowns, notes): the experiment may come back with
    its plane re-anchored at the fitted one."""
    values, unknowns, notes = exp.model.values, exp.unknown_values.copy(), []
    if isinstance(obs, (Points, Poses)):
        values, notes = _frames(exp, obs, values)
    elif isinstance(exp.method, PointContact):
        tips, _ = tool_pose(exp.model, exp.Q, values, exp.rod)
        pts = unknowns.reshape(-1, 3)
        for g in range(pts.shape[0]):
            pts[g] = tips[exp.group == g].mean(axis=0)
        unknowns = pts.reshape(-1)
        notes.append("the touched point(s) start at the mean of the nominal tips")
    elif isinstance(exp.method, Plane) and not exp.settings["plane_known"] and exp.n_poses >= 3:
        tips, _ = tool_pose(exp.model, exp.Q, values, exp.rod)
        c = tips.mean(axis=0)
        n = np.linalg.svd(tips - c, full_matrices=False)[2][-1]
        n0 = np.array(exp.settings["plane"][:3])
        n = n if n @ n0 >= 0 else -n
        exp = replace(exp, settings={**exp.settings, "plane": [*map(float, n), float(n @ c)]})
        unknowns = np.array([0.0, 0.0, float(n @ c)])
        notes.append("the plane starts as the plane fitted through the nominal tips")
    elif isinstance(exp.method, ClosedLoop) and exp.settings.get("loop") == "hinge":
        values, note = _hinge(exp, values)
        notes += [note] if note else []
    return exp, values, unknowns, notes


def _frames(exp, obs, values):
    """Base registration and tool point for the external-measurement methods."""
    notes = []
    measured = obs.xyz if isinstance(obs, Points) else obs.T[:, :3, 3]
    base_free, tool_free = _free(exp, Family.BASE), _free(exp, Family.TOOL) and isinstance(obs, Points)
    if not (base_free or tool_free):
        return values, notes
    cols = list(range(3))
    if isinstance(obs, Points) and len(exp.settings.get("measure", "xyz")) < 3:
        return values, ["partial coordinates: the frames start nominal"]
    for _ in range(ROUNDS if base_free and tool_free else 1):
        if base_free and exp.n_poses >= 3:
            tips, _ = tool_pose(exp.model, exp.Q, values, exp.rod)
            B = _frame(exp, values, Family.BASE)
            local = (tips - B[:3, 3]) @ B[:3, :3]  # the tips in the robot's base frame
            if np.linalg.matrix_rank(local - local.mean(axis=0), tol=1e-9 * exp.model.reach) >= 2:
                R, t = kabsch(local, measured[:, cols])
                T = np.eye(4)
                T[:3, :3], T[:3, 3] = R, t
                values = _set_frame(exp, values, Family.BASE, T)
        if tool_free:
            values = _tool_point(exp, values, measured)
    if base_free:
        notes.append("the base frame starts from a Kabsch registration of the nominal onto the measured points")
    if tool_free:
        notes.append("the tool point starts from a linear least-squares fit on the flange frames")
    return values, notes


def _tool_point(exp, values, measured):
    """The flange point t with base·flange_i·t ≈ measured_i (linear least squares)."""
    v = values.copy()
    tool = [exp.model.index(f"tool_{a}") for a in "xyz"]
    v[tool] = 0.0
    T = fk(exp.model, exp.Q, v)  # base · flange (the rod acts along the tool z axis, added after)
    rod = exp.rod[:, None] * T[:, :3, 2]
    A = T[:, :3, :3].reshape(-1, 3)
    b = (measured - T[:, :3, 3] - rod).reshape(-1)
    t = np.linalg.lstsq(A, b, rcond=None)[0]
    out = values.copy()
    out[tool] = t
    return out


def _hinge(exp, values):
    """Placement row from the mean hinge line of the nominal loop (base frame at identity).

    In F, the frame after Rx(α0)·Tx(a0), the hinge axis of a closed loop is (0, sin α0, cos α0)
    through (−a0, 0, 0). The nominal handle frames give its mean direction u and point c; a turn
    of the chain about F's z (θ1) puts u in the y–z plane and a shift along it (d1) puts c on
    the x axis."""
    m = exp.model
    if any(m.base_xyz) or any(m.base_rpy):
        return values, "the hinge placement starts at --placement (a base frame is set)"
    at = {p.family: m.index(p.name) for p in m.parameters if p.joint == 1 and p.family in
          (Family.A, Family.ALPHA, Family.THETA, Family.D)}
    free = {p.name for p in exp.free}
    if any(m.all_parameter_names[k] not in free for k in at.values()):
        return values, ""
    T = fk(m, exp.method.readings(exp), values)
    F = frame_matrix((values[at[Family.A]], 0.0, 0.0), (values[at[Family.ALPHA]], 0.0, 0.0))  # Rx(α0)·Tx(a0)
    TF = np.linalg.inv(F)[None] @ T
    u = TF[:, :3, 2].mean(axis=0)
    u /= np.linalg.norm(u)
    c = TF[:, :3, 3].mean(axis=0)
    phi = float(np.arctan2(u[0], u[1]))  # Rz(φ)·u has no x component
    if abs(phi) > np.pi / 2:
        phi -= np.sign(phi) * np.pi
    cz, sz = np.cos(phi), np.sin(phi)
    Rz = np.array([[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]])
    u2, c2 = Rz @ u, Rz @ c
    out = values.copy()
    out[at[Family.THETA]] += phi
    out[at[Family.D]] -= c2[2]
    out[at[Family.ALPHA]] = float(np.arctan2(u2[1], u2[2]))
    out[at[Family.A]] = -float(c2[0])
    return out, "the hinge placement (α0, a0, θ1, d1) starts from the mean hinge line of the nominal loop"


__all__ = ["kabsch", "start"]
