"""Verdicts a calibration engineer can trust, on robots built for the purpose (a prismatic-joint
arm, a UR-type arm in mm, a SCARA, a generic 6R): the two questions stay apart, and every verdict
is stable over seeds and over half and twice the pose count."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

from kinident import experiment, fk
from kinident.analysis import FiniteMoves, Status, analyze
from kinident.io import load_robot
from kinident.model import Joint, Robot
from kinident.methods.contact import with_rod

deg = np.radians

PRISMATIC = Robot("prismatic-arm", "mdh", (
    Joint("R", a=0.0, d=0.35, alpha=0.0, limits=(-2.5, 2.5)),
    Joint("R", a=0.05, d=0.0, alpha=deg(-90), limits=(-2.0, 2.0)),
    Joint("P", a=0.3, d=0.0, alpha=deg(90), limits=(0.2, 0.6)),
    Joint("R", a=0.0, d=0.1, alpha=deg(-90), limits=(-2.5, 2.5)),
    Joint("R", a=0.02, d=0.0, alpha=deg(90), limits=(-2.0, 2.0)),
    Joint("R", a=0.0, d=0.08, alpha=deg(-90), limits=(-3.0, 3.0)),
), tool_xyz=(0.03, 0.0, 0.05))

GENERIC = Robot("generic-6r", "mdh", tuple(
    Joint("R", a=a, d=d, alpha=deg(al), theta=deg(th), limits=(-2.8, 2.8))
    for a, d, al, th in ((0.0, 0.3, 0, 0), (0.07, 0.02, -71, 11), (0.42, 0.05, 13, -7),
                         (0.05, 0.38, -83, 23), (0.01, -0.03, 77, 5), (0.02, 0.07, -69, -13))),
    tool_xyz=(0.02, 0.01, 0.06))


def ur_in_mm(tmp_path):
    doc = {"name": "ur-mm", "convention": "dh", "units": {"length": "mm", "angle": "deg"},
           "joints": [{"type": "R", "a": a, "d": d, "alpha": al, "theta": 0, "limits": [-360, 360]}
                      for a, d, al in ((0, 89.159, 90), (-425, 0, 0), (-392.25, 0, 0), (0, 109.15, 90),
                                       (0, 94.65, -90), (0, 82.3, 0))],
           "tool": {"xyz": [30, 20, 60]}}
    path = tmp_path / "ur-mm.yaml"
    path.write_text(yaml.safe_dump(doc))
    return str(path)


def reachable_point(robot, rod=0.1) -> str:
    q = np.array([(lo + hi) / 2 + 0.3 * (hi - lo) / 2 for lo, hi in robot.limits])
    p = fk(with_rod(robot, rod), q[None, :])[0, :3, 3]
    return ",".join(repr(float(v)) for v in p)


def verdicts(a) -> dict:
    out = {}
    for p in a.parameters:
        out[p.name] = (p.status, p.estimated, p.finite_moves, p.cause)
    return out


def _robot(name, tmp_path):
    return {"prismatic": PRISMATIC, "generic": GENERIC, "scara": load_robot("scara"),
            "ur-mm": load_robot(ur_in_mm(tmp_path))}[name]


CASES = [("prismatic", "position"), ("prismatic", "fixed-point"), ("generic", "position"),
         ("generic", "fixed-point"), ("scara", "position"), ("scara", "fixed-point"), ("ur-mm", "position"),
         ("ur-mm", "fixed-point"), ("generic", "plane")]


@pytest.mark.parametrize("name,method", CASES)
def test_verdicts_stable_over_seeds_and_pose_counts(name, method, tmp_path):
    robot = _robot(name, tmp_path)
    opts = {"point": reachable_point(robot), "rod": 0.1} if method == "fixed-point" else {}
    if method == "plane":  # a horizontal plane through a reachable tip
        opts = {"plane": f"0,0,1,{float(reachable_point(robot).split(',')[2])!r}"}
    # one row per plane contact: 0.5× of the default 32 would be fewer rows than unknowns, which is
    # "excitation", not instability; the plane starts from 80 poses
    n = 80 if method == "plane" else experiment(robot, method, opts, seed=0).n_poses
    runs = [analyze(robot, method, opts, seed=s, poses=c) for s, c in ((0, n), (1, n), (2, n // 2), (3, 2 * n))]
    ref = verdicts(runs[0])
    for a in runs[1:]:
        assert verdicts(a) == ref, (name, method, a.poses)
        assert a.rank == runs[0].rank and a.complete_rank == runs[0].complete_rank
    for a in runs:
        for p in a.parameters:  # question 1 and question 2 never contradict each other in a row
            if p.status is Status.IDENTIFIABLE:
                assert p.finite_moves in (FiniteMoves.IDENTIFIED, FiniteMoves.ABSORBED)
                assert p.estimated == (p.finite_moves is FiniteMoves.IDENTIFIED)
            else:
                assert not p.estimated
            if p.relation is not None:  # relations name only kept parameters
                assert all(a.status(q) is Status.IDENTIFIABLE for q in p.relation.partners)


def test_ur_in_mm_equals_ur_in_m(tmp_path):
    """A UR-type arm given in mm is the same robot as in m: same table, same verdicts."""
    mm = load_robot(ur_in_mm(tmp_path))
    import dataclasses

    m = dataclasses.replace(load_robot("ur5"), tool_xyz=(0.03, 0.02, 0.06))
    opts = {"base": "free", "tool": "free"}  # a tracker in its own frame, the marker on the flange
    Q = experiment(m, "position", opts, seed=0).Q
    a, b = analyze(mm, "position", opts, poses=Q), analyze(m, "position", opts, poses=Q)
    assert [v for v in verdicts(a).values()] == [v for v in verdicts(b).values()]
    # 4 per revolute joint + 6 − 3 (a point does not see the marker's orientation): 27; the DH
    # columns miss the tilts about y at the parallel joints 3 and 4 (Hayati's β2, β3).
    assert (a.rank, a.complete_rank) == (b.rank, b.complete_rank) == (25, 27)
    assert a.missing_directions == b.missing_directions == ["rotation about y at joint 3", "rotation about y at joint 4"]


def test_weak_parameters_alone_but_not_together():
    """PUMA position with the target 0.1 m along z6 and that length known: the wrist's tip circle
    has three observables (radius √(a5² + d6²·sin²α5), height d5 + d6·cos α5, phase
    θ5 + atan2(−d6·sin α5, a5)) for a5, d5, α5, θ5. With one of α5, θ5 held, three parameters
    for three observables: each ● can be added alone; both together cannot (an exact family)."""
    a = analyze("puma560", "position", {"rod": 0.1}, fix={"d6": 0.1}, seed=0)
    assert a.status("alpha5") is a.status("theta5") is Status.WEAK
    est = a.estimated
    assert est.can_add_alone() == ["alpha5", "theta5"]
    assert est.weak_groups == [("alpha5", "theta5")] and est.weak_together == ()
    assert a.to_dict()["estimated_set"]["weak_groups"] == [["alpha5", "theta5"]]
    assert any("not together: α5 with θ5" in n for n in a.notes)


def test_weak_parameter_absorbed_when_the_rod_is_free():
    """Without --fix the target offset d6 is free: moving α5 is absorbed by D5 and D6 (the radius
    and height of the tip circle), so α5 cannot be added even alone."""
    a = analyze("puma560", "position", {"rod": 0.1}, seed=0)
    p = a.parameter("alpha5")
    assert p.finite_moves is FiniteMoves.ABSORBED and set(p.absorbed_by[:2]) == {"d5", "d6"}


def test_fixed_point_estimated_set():
    """Question 2: the 15 ○ parameters and the point are all identified for finite moves; the
    wrist's ● α5 and θ5 cannot be added even alone: fixing α5 at −90° + ε is absorbed exactly by
    D5 and a common scale cos ε of the other lengths and the point (hand-derived: the tip in
    frame 5 is (a5, −d6·sin α5, d6·cos α5 + d5); with a5 = 0 it becomes c·(0, d6, 0) for
    α5 = −(90° − ε), d5 = −d6·sin ε, c = cos ε, and every other length and the point scale by c),
    θ5 likewise by A5 and the scale 1/cos ε. The rod pins the scale at first order only."""
    a = analyze("puma560", "fixed-point", seed=0)
    est = a.estimated
    ident = {nm for nm, s in ((p.name, p.status) for p in a.parameters) if s is Status.IDENTIFIABLE}
    assert set(est.names) == ident and not est.left
    assert all(a.parameter(nm).estimated and a.parameter(nm).finite_moves is FiniteMoves.IDENTIFIED for nm in ident)
    assert all(est.verdicts[u].verdict is FiniteMoves.IDENTIFIED for u in est.unknowns)
    for w, partner in (("alpha5", "d5"), ("theta5", "a5")):
        p = a.parameter(w)
        assert not p.estimated and p.finite_moves is FiniteMoves.ABSORBED
        assert p.absorbed_by[0] == partner
        assert {"a2", "d4", "point1_x"} <= set(p.absorbed_by)  # the scale moves too
        assert set(p.finite_check.scale) == {"a2", "a3", "d4", "point1_x", "point1_y", "point1_z"}
    assert est.can_add_alone() == [] and est.weak_groups == []
    for p in a.parameters:  # no row says both "identifiable" and "not identifiable"
        assert not (p.status is Status.IDENTIFIABLE and p.estimated and p.finite_moves is FiniteMoves.ABSORBED)
