"""Completeness against a complete error model, relations and causes that name what is really
there (groups, partial scale, absorption by the method's unknowns), the chunked factor, and the
plane's h normalisation."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from kinident import experiment
from kinident.analysis import Cause, RelationKind, Status, analyze, factor
from kinident.analysis.classify import classify
from kinident.io import load_robot
from kinident.kinematics import tool_pose

BASE_TOOL_FREE = {"base": "free", "tool": "free"}


def with_marker(name, xyz):
    return dataclasses.replace(load_robot(name), tool_xyz=xyz)


@pytest.mark.parametrize("robot,xyz,conv,expected", [
    # 4 per revolute joint + 2 per prismatic + 6 − 3 (a point does not see the marker's orientation)
    ("ur10", (0.05, 0.03, 0.1), None, (25, 27, ["rotation about y at joint 3", "rotation about y at joint 4"])),
    ("ur10", (0.05, 0.03, 0.1), "hayati", (27, 27, [])),
    ("ur5", (0.0, 0.0, 0.0), None, (23, 25, ["rotation about y at joint 3", "rotation about y at joint 4"])),
    ("stanford", (0.0, 0.0, 0.1), None, (22, 23, ["rotation about y at joint 4"])),
    ("scara", (0.05, 0.03, 0.1), None, (14, 17, ["rotation about y at joint 2", "rotation about y at joint 3",
                                               "rotation about y at joint 4"])),
    # Hayati cannot replace the quill's d (a prismatic row): its tilt stays missing
    ("scara", (0.05, 0.03, 0.1), "hayati", (16, 17, ["rotation about y at joint 3"])),
])
def test_complete_rank(robot, xyz, conv, expected):
    a = analyze(with_marker(robot, xyz), "position", BASE_TOOL_FREE, convention=conv, profiles=False)
    assert (a.rank, a.complete_rank, a.missing_directions) == expected


def test_convention_change_is_explained():
    """puma560 position: dh 15, mdh 16, hayati 17; the report names what each lacks."""
    ranks = {}
    for conv in ("dh", "mdh", "hayati"):
        a = analyze("puma560", "position", convention=conv, profiles=False)
        ranks[conv] = a.rank
        others = a.completeness.conventions
        assert all(others[c]["rank"] == ranks.get(c, others[c]["rank"]) for c in others)
    assert ranks == {"dh": 15, "mdh": 16, "hayati": 17}
    a = analyze("puma560", "position", profiles=False)
    assert a.missing_directions == ["rotation about y at joint 3"]  # axes 2 ∥ 3: Hayati's β2
    assert any("hayati 17 of 17, complete" in n for n in a.notes)


def test_complete_columns_match_finite_differences():
    """Each extra column is the derivative of the measured point along its error twist: compare
    with a central difference of a robot whose segment carries that small rigid motion."""
    exp = experiment("puma560", "position", seed=0, poses=8)
    from kinident.analysis.complete import complement_directions, twist_columns
    from kinident.kinematics import walk

    dirs = complement_directions(exp.model, exp.Q[0])
    row = factor.row_scale(exp, exp.n_poses * 3, exp.model.reach)
    cols = twist_columns(exp, dirs)(exp, exp.simulate(), row) / row[:, None]
    L = exp.model.reach
    for c, (seg, ref, vec, _) in enumerate(dirs):
        def tip(h):
            w = walk(exp.model, exp.Q, frames=True)
            A, o = (np.stack(w.axes, 2), w.origin) if ref is None else (
                np.stack([np.broadcast_to(x, (8, 3)) for x in w.step_frame[ref]], 2),
                np.broadcast_to(w.step_origin[ref], (8, 3)))
            om, v = A @ (h * vec[:3]), A @ (h * vec[3:] * L)
            p = w.origin
            # a small rigid motion of everything after the segment's frame: rotate about o, translate
            theta = np.linalg.norm(om, axis=1, keepdims=True)
            k = om / np.where(theta > 0, theta, 1)
            r = p - o
            rot = r * np.cos(theta) + np.cross(k, r) * np.sin(theta) + k * (k * r).sum(1, keepdims=True) * (1 - np.cos(theta))
            return o + rot + v
        h = 1e-6
        fd = ((tip(h) - tip(-h)) / (2 * h)).reshape(-1)
        assert np.allclose(cols[:, c], fd, rtol=1e-6, atol=1e-8), dirs[c][3]


def test_chunked_factor_equals_one_block(monkeypatch):
    """Accumulating R over chunks of poses gives the same singular values and table."""
    exp = experiment("puma560", "fixed-point", seed=0, poses=200)
    one = classify(exp)
    small = factor.accumulate(exp, factor.robot_columns(exp), chunk_rows=30)  # 10 poses per chunk
    many = classify(exp, F=small)
    assert [p.status for p in one.parameters] == [p.status for p in many.parameters]
    assert np.allclose(one.singular_values, many.singular_values, rtol=1e-10, atol=1e-12 * one.singular_values[0])


def test_progress_is_called_for_large_runs():
    msgs = []
    analyze("puma560", "position", poses=30_000, profiles=False, progress=msgs.append)
    assert msgs and all(isinstance(m, str) and m for m in msgs)


def test_parallel_chain_is_one_group():
    a = analyze("ur5", "position", {"rod": 0.1}, profiles=False)
    d3, d4 = a.parameter("d3"), a.parameter("d4")
    assert d3.group == d4.group == a.parameter("d2").group is not None
    assert "only D2 + D3 + D4 is identifiable" in d3.note and "only D2 + D3 + D4 is identifiable" in d4.note
    assert d3.cause is d4.cause is Cause.PARALLEL_AXIS


def test_scara_parallel_chain_signs():
    """SCARA position: z1 ∥ z2 and α2 = 180° flips z3, z4: only D1 + D2 − D3 − D4 is seen."""
    a = analyze("scara", "position", profiles=False)
    notes = {p.name: p.note for p in a.parameters if p.cause is Cause.PARALLEL_AXIS}
    assert notes and all("only D1 + D2 − D3 − D4 is identifiable" in n for n in notes.values())
    assert all("Hayati" not in n for n in notes.values())  # Hayati cannot remove a prismatic row's d


def test_partial_scale_and_the_reference_that_does_not_pin_it():
    """SCARA fixed-point: scaling the horizontal lengths a1, a2 keeps every contact on one point
    (the point scales with them); the vertical rod fixes no horizontal scale."""
    a = analyze("scara", "fixed-point", {"point": "0.435,0.341,0.137"}, profiles=False)
    rel = a.parameter("a2").relation
    assert rel.kind is RelationKind.PARTIAL_SCALE and set(rel.scaled) == {"a1", "a2"}
    assert a.parameter("a2").cause is Cause.LINEAR_ENTRY
    assert "does not pin" in a.parameter("a2").note
    assert any("Joint 3 does not move" in n for n in a.notes)  # the quill never moves on contact poses


def test_closed_loop_d7_is_the_scale_not_a_list():
    """D6 (the rod) known: D7 lies on the same axis, so a change of it is a scale of all lengths."""
    a = analyze("puma560", "closed-loop", profiles=False)
    d7 = a.parameter("d7")
    assert d7.relation.kind is RelationKind.SCALE and d7.cause is Cause.LINEAR_ENTRY
    assert "duplicates" not in d7.note
    assert "D7 takes its place" in a.parameter("d6").note


def test_known_tool_offset_keeps_the_scale():
    robot = dataclasses.replace(load_robot("puma560"), tool_xyz=(0.0, 0.0, 0.1))
    a = analyze(robot, "fixed-point", profiles=False)
    free = a.parameter("d6").if_free
    assert free.relation.kind is RelationKind.SCALE and free.cause is Cause.LINEAR_ENTRY


def test_fourbar_scale_names_no_fixed_length():
    a = analyze("fourbar", "closed-loop", profiles=False)
    scales = [p for p in a.parameters if p.cause is Cause.LINEAR_ENTRY]
    assert scales and all("no length is known" in p.note for p in scales)
    assert not any("fixed" in p.note for p in scales)


def test_absorbed_by_the_unknowns():
    a = analyze("puma560", "fixed-point", profiles=False)
    for nm in ("d1", "theta1"):
        p = a.parameter(nm)
        assert p.cause is Cause.ABSORBED and "point1" in p.note
    assert a.parameter("theta6").cause is Cause.NO_EFFECT  # the rod lies on z6
    pl = analyze("puma560", "plane", profiles=False)
    assert pl.parameter("d1").cause is Cause.ABSORBED and "plane_h" in pl.parameter("d1").note


def test_relations_name_only_kept_parameters():
    for args in (("scara", "fixed-point", {"point": "0.435,0.341,0.137"}), ("puma560", "fixed-point", {}),
                 ("fourbar", "closed-loop", {})):
        a = analyze(*args, profiles=False)
        for p in a.parameters:
            if p.relation is not None:
                assert all(a.status(q) is Status.IDENTIFIABLE for q in p.relation.partners), (args, p.name)


def test_plane_h_is_normalised_with_the_normal():
    """--plane 0,0,2,0.6 is n = (0, 0, 1), h = 0.3: the poses touch z = 0.3."""
    exp = experiment("puma560", "plane", {"plane": "0,0,2,0.6"}, poses=8, seed=0)
    assert exp.settings["plane"] == pytest.approx([0, 0, 1, 0.3])
    p, _ = tool_pose(exp.model, exp.Q, exp.model.values, exp.rod)
    assert np.allclose(p[:, 2], 0.3, atol=1e-9)


def _table(a):
    return [(p.name, p.status, p.estimated, p.finite_moves) for p in a.parameters]


def test_rounded_alpha_gives_the_same_table_with_a_note():
    """α5 = −1.5708 instead of −π/2: at those exact values α5 becomes ◎ with coefficients of
    ~1e-6; taken within rounding (1e-4 rad) it is ● as at −π/2, and the row says so."""
    exact = analyze("puma560", "fixed-point", seed=0)
    robot = load_robot("puma560").with_values({"alpha5": -1.5708})
    a = analyze(robot, "fixed-point", seed=0)
    assert _table(a) == _table(exact)
    assert "holds only within the rounding" in a.parameter("alpha5").rounding_note
    assert any("α5 = -1.5708 rad as −π/2" in n and "0.0001 rad" in n for n in a.notes)
    assert not any("within rounding" in n for n in exact.notes)


@pytest.mark.parametrize("method", ["fixed-point", "position", "closed-loop"])
def test_nominal_values_rounded_at_1e_4_give_the_same_table(method):
    robot = load_robot("puma560")
    rounded = robot.with_values({nm: round(v, 4) for nm, v in robot.nominal().items()})
    a, b = analyze(robot, method, seed=0), analyze(rounded, method, seed=0)
    assert _table(a) == _table(b)
    assert a.rank == b.rank and a.complete_rank == b.complete_rank


def test_scara_multi_rod_partial_scale_of_three_lengths():
    """A SCARA with a3 ≠ 0 on rods of known lengths along z: scaling a1, a2, a3 together (and the
    point's horizontal position) keeps every contact; the relation says so instead of writing the
    scale out as duplicates (A1 − 20·A3, A2 − 15·A3, ...)."""
    from kinident import fk
    from kinident.methods.contact import with_rod

    robot = load_robot("scara").with_values({"a3": 0.02})
    p = fk(with_rod(robot, 0.1), np.array([[0.3, 0.8, 0.1, 0.4]]))[0, :3, 3]
    a = analyze(robot, "multi-rod", {"point": ",".join(repr(float(v)) for v in p), "rods": "0.1,0.07"},
                profiles=False)
    rel = a.parameter("a3").relation
    assert rel.kind is RelationKind.PARTIAL_SCALE and set(rel.scaled) == {"a1", "a2", "a3"}
    # Kept partner a1 carries a2 (col_a2 = β·col_a1 on these two-configuration poses), so the scale
    # reads b = −(φ_a1 + β·φ_a2)/φ_a3: a change of a3 is the common scale of all three.
    beta = a.parameter("a2").relation.partners["a1"]
    assert set(rel.partners) == {"a1"}
    assert rel.partners["a1"] == pytest.approx(-(0.325 + beta * 0.275) / 0.02, rel=1e-6)
