"""The identifiability analysis against independently derived results (the notes' PUMA tables,
hand derivations on the planar arm) and its invariants (pose order, units, base transform)."""
from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kinident import Family, experiment, fk
from kinident.analysis import Cause, FiniteMoves, RelationKind, Status, analyze
from kinident.cli import main
from kinident.io.robot_file import MODELS_DIR, load_robot
from kinident.methods.contact import with_rod

FAST = settings(max_examples=3, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])

PUMA_NAMES = [f"{f}{i}" for f, r in (("a", range(6)), ("d", range(1, 7)), ("alpha", range(6)),
                                     ("theta", range(1, 7))) for i in r]
PUMA_X = {"a0", "d1", "alpha0", "theta1", "theta6"}


def statuses(a) -> dict[str, Status]:
    return {p.name: p.status for p in a.parameters}


def param(a, name):
    return next(p for p in a.parameters if p.name == name)


def same_singular_values(s1, s2, rtol=1e-9) -> bool:
    """Equal to `rtol` relative above the rank threshold; below it (the rank-deficient part) both
    only need to be zero to the analysis' own RTOL·σ_max: those values are the poses' constraint
    residual (IK solved to ~1e-12 m) and rounding, not geometry, so they differ between two
    equally valid sets of readings."""
    from kinident.analysis.rank import RTOL
    s1, s2 = np.asarray(s1), np.asarray(s2)
    if s1.shape != s2.shape:
        return False
    cut = RTOL * max(s1[0], s2[0])
    live = (s1 > cut) | (s2 > cut)
    tol = rtol * np.maximum(np.abs(s1), np.abs(s2))
    return bool(np.all(np.abs(s1 - s2)[live] <= tol[live]) and np.all(np.maximum(s1, s2)[~live] <= cut))


# -- the notes' PUMA 560 cases --------------------------------------------------------------

@pytest.fixture(scope="module")
def fixed_point():
    return analyze("puma560", "fixed-point", seed=0)


@pytest.fixture(scope="module")
def multi_point():
    return analyze("puma560", "multi-point", seed=0)


@pytest.fixture(scope="module")
def multi_rod():
    return analyze("puma560", "multi-rod", seed=0)


@pytest.fixture(scope="module")
def closed_loop():
    return analyze("puma560", "closed-loop", seed=0, profiles=False)


def expected_fixed_point() -> dict[str, Status]:
    exp = {nm: Status.IDENTIFIABLE for nm in PUMA_NAMES}
    exp.update({nm: Status.UNIDENTIFIABLE for nm in PUMA_X})
    exp.update(d3=Status.COMBINATION, d6=Status.KNOWN, alpha5=Status.WEAK, theta5=Status.WEAK)
    return exp


def test_fixed_point_statuses(fixed_point):
    a = fixed_point
    assert [p.name for p in a.parameters] == PUMA_NAMES
    assert statuses(a) == expected_fixed_point()
    assert sum(s is Status.IDENTIFIABLE for s in statuses(a).values()) == 15
    assert a.rank == 15
    marks = {p.name: p.mark for p in a.parameters}
    assert {nm for nm, m in marks.items() if m == "×"} == PUMA_X
    assert {nm for nm, m in marks.items() if m == "◎"} == {"d3"}
    assert {nm for nm, m in marks.items() if m == "●"} == {"alpha5", "theta5"}
    assert {nm for nm, m in marks.items() if m == "="} == {"d6"}
    # The rod d6 is the method's known length; were it unknown it would be ◎ (the scale).
    d6 = param(a, "d6")
    assert d6.known_value == pytest.approx(0.1, rel=1e-12)
    assert d6.if_free is not None and d6.if_free.status is Status.COMBINATION and d6.if_free.mark == "◎"


def test_fixed_point_relations(fixed_point):
    a = fixed_point
    d3 = param(a, "d3").relation
    assert set(d3.partners) == {"d2"} and d3.partners["d2"] == pytest.approx(1.0, rel=1e-9)
    assert param(a, "d6").relation is None  # known: no relation of its own
    assert param(a, "d6").if_free.relation.kind is RelationKind.SCALE
    # Hand-derived: in frame 5 the tip is Rx(α5)·(a5, 0, d6) = (a5, −d6 sin α5, d6 cos α5), so
    # with α5 = −90°, a5 = 0: ∂p/∂α5 = (0, 0, d6) = d6·∂p/∂d5 and ∂p/∂θ5 = ẑ × p = (−d6, 0, 0)
    # = −d6·∂p/∂a5, with d6 = 0.1 m (the probe rod).
    al5 = param(a, "alpha5").relation
    assert set(al5.partners) == {"d5"} and al5.partners["d5"] == pytest.approx(0.1, rel=1e-9)
    th5 = param(a, "theta5").relation
    assert set(th5.partners) == {"a5"} and th5.partners["a5"] == pytest.approx(-0.1, rel=1e-9)
    for nm in PUMA_X:  # no first-order effect at all: nothing to relate to
        assert param(a, nm).relation is None


def test_fixed_point_scale_relation_is_the_scale(fixed_point):
    """d6's relation ties each length in proportion to its nominal value: b_j = −φ_j/φ_d6.
    The column of d3 equals that of d2 (parallel axes), so the base column d2 carries d2 + d3."""
    a = fixed_point
    nominal = a.experiment.model.nominal()
    nominal["d2"] += nominal.pop("d3")
    rel = param(a, "d6").if_free.relation
    assert set(rel.partners) == {"a2", "a3", "d2", "d4"}  # the nonzero lengths of the base set
    for nm, b in rel.partners.items():
        assert b == pytest.approx(-nominal[nm] / nominal["d6"], rel=1e-9), nm


def test_incremental_rank_column(fixed_point):
    ranks = [p.rank for p in fixed_point.parameters]
    assert ranks == sorted(ranks) and ranks[-1] == fixed_point.rank
    for prev, p in zip([0] + ranks, fixed_point.parameters):  # only ○ raise the rank
        assert (p.rank == prev + 1) == (p.status is Status.IDENTIFIABLE)


def test_order_swaps_which_twin_is_dependent():
    """d2 and d3 have identical columns: whichever comes first in the order is the ○ one."""
    order = list(PUMA_NAMES)
    i, j = order.index("d2"), order.index("d3")
    order[i], order[j] = "d3", "d2"
    free = [nm for nm in order if nm != "d6"]  # d6 (the rod) is known: not in the order
    a = analyze("puma560", "fixed-point", seed=0, order=free, profiles=False)
    assert [p.name for p in a.parameters] == order  # the known d6 stays at its table position
    assert a.status("d3") is Status.IDENTIFIABLE and a.status("d2") is Status.COMBINATION
    assert set(param(a, "d2").relation.partners) == {"d3"}
    assert a.rank == 15
    with pytest.raises(Exception, match="once"):
        analyze("puma560", "fixed-point", seed=0, order=free[:-1], profiles=False)


def test_order_does_not_change_the_cause():
    order = list(PUMA_NAMES)
    i, j = order.index("d2"), order.index("d3")
    order[i], order[j] = "d3", "d2"
    order.remove("d6")  # known: not in the order
    a = analyze("puma560", "fixed-point", seed=0, order=order, profiles=False)
    assert param(a, "d2").cause is Cause.PARALLEL_AXIS


def test_multi_point_same_as_fixed_point(multi_point, fixed_point):
    assert statuses(multi_point) == statuses(fixed_point)
    assert multi_point.rank == 15


def test_multi_rod(multi_rod):
    a = multi_rod
    assert a.rank == 18
    st_ = statuses(a)
    assert {nm for nm, s in st_.items() if s is Status.COMBINATION} == {"d3"}
    assert {nm for nm, s in st_.items() if s is Status.UNIDENTIFIABLE} == PUMA_X
    assert st_["d6"] is st_["alpha5"] is st_["theta5"] is Status.IDENTIFIABLE
    assert not any(p.finite_moves is FiniteMoves.ABSORBED for p in a.parameters)
    assert sum(s is Status.IDENTIFIABLE for s in st_.values()) == 18


def test_closed_loop(closed_loop):
    a = closed_loop
    st_ = statuses(a)
    assert len(st_) == 28
    assert st_.pop("theta7") is Status.COMPUTED
    assert param(a, "theta7").mark == "#"
    assert st_.pop("d6") is Status.KNOWN  # the rod: the known length
    assert param(a, "d6").if_free.status is Status.COMBINATION
    assert {nm for nm, s in st_.items() if s is Status.COMBINATION} == {"d3", "d7"}
    assert all(s is Status.IDENTIFIABLE for nm, s in st_.items() if nm not in ("d3", "d7"))
    assert a.rank == 24


def test_closed_loop_handle_on_hinge_axis():
    """a6 = 0: the handle sits on the hinge axis, so a rotation θ6 of the last arm joint is the
    same motion as the (computed) hinge angle."""
    a = analyze("puma560", "closed-loop", seed=0, options={"handle": 0.0}, profiles=False)
    assert a.status("theta6") is not Status.IDENTIFIABLE
    assert a.status("theta7") is Status.COMPUTED


# -- the planar 3R arm, derived by hand --------------------------------------------------------

def test_planar_in_plane_position():
    """x = a0 + a1 cos θ1 + a2 cos θ12 + l3 cos θ123, y likewise (all α = 0, all z parallel).
    Columns (x, y): a0 → (1, 0), a1 → u(θ1), a2 → u(θ12), θ1 → ẑ×(p − o1), θ2 → a2 u⊥(θ12) +
    l3 u⊥(θ123), θ3 → l3 u⊥(θ123): six independent functions of q, so rank 6. d_i moves along
    z only: no in-plane effect at any order (×). α_i tilts the plane about an in-plane axis:
    first-order motion is along z, the in-plane change is ~ε² (●, with no first-order relation).
    """
    a = analyze("planar3r", "position", options={"measure": "x,y"}, seed=0)
    st_ = statuses(a)
    assert a.rank == 6
    for nm in ("a0", "a1", "a2", "theta1", "theta2", "theta3"):
        assert st_[nm] is Status.IDENTIFIABLE, nm
    for nm in ("d1", "d2", "d3"):
        assert st_[nm] is Status.UNIDENTIFIABLE, nm
    for nm in ("alpha0", "alpha1", "alpha2"):
        assert st_[nm] is Status.WEAK, nm
        assert param(a, nm).relation is None and param(a, nm).order == 2


PLANAR_FP = {"options": {"point": "1.2,0.8,0", "rod": 0}}


def test_planar_fixed_point_tool_length_known():
    """Tip always at one unknown point P. A common translation (a0, d1, d2, d3) and a rotation
    of the whole arm about the base axes (θ1, α0) move every tip to the same new point: the
    point absorbs them (×). a1, a2 change the tip with q (○); α1, α2 tilt the links out of the
    plane by a pose-dependent amount, seen in z (○); θ2, θ3 ○. With the tool length l3 known
    (not a parameter) the scale is pinned: no scale relation."""
    a = analyze("planar3r", "fixed-point", seed=0, **PLANAR_FP)
    st_ = statuses(a)
    ident = {"a1", "a2", "alpha1", "alpha2", "theta2", "theta3"}
    assert {nm for nm, s in st_.items() if s is Status.IDENTIFIABLE} == ident
    # d3 carries the (zero) rod: known, the method's length reference; free it would be × too.
    assert st_["d3"] is Status.KNOWN and param(a, "d3").if_free.status is Status.UNIDENTIFIABLE
    assert {nm for nm, s in st_.items() if s is Status.UNIDENTIFIABLE} == set(st_) - ident - {"d3"}
    assert a.rank == 6
    assert not any(p.relation is not None and p.relation.kind is RelationKind.SCALE for p in a.parameters)


@pytest.fixture(scope="module")
def planar_fp_tool():
    robot = load_robot("planar3r").with_families(Family.TOOL)  # l3 = tool_x becomes a parameter
    return analyze(robot, "fixed-point", seed=0, profiles=False, **PLANAR_FP)


def test_planar_fixed_point_scale_coefficients(planar_fp_tool):
    """Scaling every length by (1 + ε) scales every tip, and P with it: a1·c_a1 + a2·c_a2 +
    l3·c_l3 = 0 modulo the point, i.e. c_l3 = −(a1/l3)·c_a1 − (a2/l3)·c_a2 = −2·c_a1 − 1.6·c_a2."""
    p = param(planar_fp_tool, "tool_x")
    assert p.status is Status.COMBINATION
    assert set(p.relation.partners) == {"a1", "a2"}
    assert p.relation.partners["a1"] == pytest.approx(-1.0 / 0.5, rel=1e-9)
    assert p.relation.partners["a2"] == pytest.approx(-0.8 / 0.5, rel=1e-9)


def test_planar_fixed_point_scale_relation_kind(planar_fp_tool):
    p = param(planar_fp_tool, "tool_x")
    assert p.relation.kind is RelationKind.SCALE
    assert p.cause is Cause.LINEAR_ENTRY


def test_scale_relations_are_proportional_to_nominal():
    # Well-spread poses: the only other dependency is d3 = d2, so the scale relation of d6 must
    # read b_j = -l_j / l_d6 over the base lengths, with d2 carrying d2 + d3 (hand-derived:
    # sum_j l_j dr/dl_j = r, absorbed by the unknown point).
    # d6 (the rod) is known; its relation is the one it would have were it unknown (if_free).
    a = analyze("puma560", "multi-point", seed=0, profiles=False)
    assert a.status("d6") is Status.KNOWN
    rows = [p.if_free if p.status is Status.KNOWN else p for p in a.parameters]
    nominal = a.experiment.model.nominal()
    for p in rows:  # a duplicate column (d3 = d2) carries its twin's length too
        if p.relation is not None and len(p.relation.partners) == 1:
            (twin, c), = p.relation.partners.items()
            if abs(c - 1) < 1e-9:
                nominal[twin] += nominal[p.name]
    scales = [p for p in rows if p.relation is not None and p.relation.kind is RelationKind.SCALE]
    assert [p.name for p in scales] == ["d6"]
    for p in scales:
        for nm, b in p.relation.partners.items():
            assert b == pytest.approx(-nominal[nm] / nominal[p.name], rel=1e-6, abs=1e-9), (p.name, nm)


def test_excitation_dependencies_are_not_called_scale():
    # 2 poses per point: d4 and d5 depend on a1 and others for lack of poses, not by scaling.
    a = analyze("puma560", "multi-point", poses=4, seed=0, profiles=False)
    for nm in ("d4", "d5"):
        p = next(p for p in a.parameters if p.name == nm)
        if p.relation is not None:
            assert p.relation.kind != "scale", nm


# -- invariants --------------------------------------------------------------------------------

_SETUPS: dict = {}


def _setup(method):
    if method not in _SETUPS:
        _SETUPS[method] = experiment("puma560", method, seed=0)
    return _SETUPS[method]


@FAST
@given(method=st.sampled_from(["fixed-point", "multi-point", "multi-rod"]), data=st.data())
def test_pose_order_does_not_matter(method, data):
    s = _setup(method)
    perm = np.array(data.draw(st.permutations(range(s.n_poses))))
    rods = s.rod + s.settings["rods"][0]  # the front door takes absolute rod lengths
    a = analyze(s, profiles=False)
    b = analyze("puma560", method, poses=s.Q[perm], group=s.group[perm], rod=rods[perm], profiles=False)
    assert statuses(a) == statuses(b)
    assert [p.cause for p in a.parameters] == [p.cause for p in b.parameters]
    assert a.rank == b.rank
    assert same_singular_values(a.singular_values, b.singular_values)


def _puma_doc() -> dict:
    return yaml.safe_load((MODELS_DIR / "puma560.yaml").read_text())


@pytest.fixture(scope="module")
def unit_files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("units")
    m_doc, mm_doc = _puma_doc(), _puma_doc()
    m_doc["units"] = {"length": "m", "angle": "deg"}
    mm_doc["units"] = {"length": "mm", "angle": "deg"}
    for j in mm_doc["joints"]:
        j["a"] *= 1000
        j["d"] *= 1000
    dm = mm_doc["defaults"]  # the robot's own settings are lengths in the file's units too
    dm["rod"] *= 1000
    dm["rods"] = [v * 1000 for v in dm["rods"]]
    dm["point"] = [v * 1000 for v in dm["point"]]
    dm["points"] = [[v * 1000 for v in p] for p in dm["points"]]
    dm["plane"] = [*dm["plane"][:3], dm["plane"][3] * 1000]
    dm["placement"] = [dm["placement"][0], dm["placement"][1] * 1000, dm["placement"][2], dm["placement"][3] * 1000]
    (folder / "puma_m.yaml").write_text(yaml.safe_dump(m_doc))
    (folder / "puma_mm.yaml").write_text(yaml.safe_dump(mm_doc))
    return str(folder / "puma_m.yaml"), str(folder / "puma_mm.yaml")


def test_mm_file_is_the_same_robot(unit_files):
    r_m, r_mm = (load_robot(f) for f in unit_files)
    assert np.allclose(r_m.values, r_mm.values, rtol=1e-12, atol=1e-15)
    assert r_m.reach == pytest.approx(r_mm.reach, rel=1e-12)


@FAST
@given(method=st.sampled_from(["position", "fixed-point"]), seed=st.integers(0, 2**16))
def test_units_do_not_matter(unit_files, method, seed):
    f_m, f_mm = unit_files
    opts = {"point": "0.6,-0.4,0.3"} if method == "fixed-point" else {}  # metres for both files
    Q = experiment(f_m, method, seed=seed, options=opts).Q
    a = analyze(f_m, method, poses=Q, options=opts, profiles=False)
    b = analyze(f_mm, method, poses=Q, options=opts, profiles=False)
    assert statuses(a) == statuses(b)
    assert a.rank == b.rank
    assert same_singular_values(a.singular_values, b.singular_values)


@FAST
@given(method=st.sampled_from(["position", "fixed-point"]),
       xyz=st.tuples(*[st.floats(-2, 2)] * 3), rpy=st.tuples(*[st.floats(-np.pi, np.pi)] * 3))
def test_base_transform_does_not_matter(method, xyz, rpy):
    robot = load_robot("puma560")
    moved = dataclasses.replace(robot, base_xyz=xyz, base_rpy=rpy)
    Q = _setup(method).Q
    opts = {}
    if method == "fixed-point":  # the touched point moves rigidly with the base
        tips = fk(with_rod(moved, 0.1), Q)[:, :3, 3]
        assert np.ptp(tips, axis=0).max() < 1e-9
        opts = {"point": ",".join(repr(float(v)) for v in tips[0])}
    a = analyze(robot, method, poses=Q, profiles=False)
    b = analyze(moved, method, poses=Q, options=opts, profiles=False)
    assert statuses(a) == statuses(b)
    assert a.rank == b.rank
    assert same_singular_values(a.singular_values, b.singular_values)


# -- table, dict, JSON ----------------------------------------------------------------------

def test_table(fixed_point):
    import pandas as pd

    t = fixed_point.table
    assert isinstance(t, pd.DataFrame)
    # The JSON row's columns plus the note; the known rod d6 adds its value and its if-free row.
    assert list(t.columns) == ["name", "symbol", "status", "mark", "rank", "relation", "relation_kind", "group",
                               "cause", "estimated", "finite_moves", "absorbed_by", "note",
                               "known_value", "if_free"]
    assert t.set_index("name").loc["d6", "status"] == "known"
    assert t.set_index("name").loc["d6", "if_free"] == "combination"
    assert t.set_index("name").loc["d3", "note"] == param(fixed_point, "d3").note != ""
    assert list(t["name"]) == PUMA_NAMES
    assert t.set_index("name").loc["d3", "relation"] == "d2 + d3"
    assert (t["status"] == "identifiable").sum() == fixed_point.rank


ROW_KEYS = {"name", "symbol", "status", "mark", "rank", "relation", "relation_kind", "group", "cause", "note",
            "estimated", "finite_moves", "absorbed_by"}
TOP_KEYS = {"robot", "method", "poses", "rank", "complete_rank", "missing_directions", "condition_number",
            "singular_values", "rank_tolerance", "parameters", "conventions", "version", "seed", "reach_L",
            "convention", "settings", "options", "unknowns", "known", "poses_source", "notes", "warnings"}


@pytest.mark.parametrize("fixture", ["fixed_point", "multi_rod", "closed_loop"])
def test_to_dict_schema(fixture, request):
    from kinident.version import __version__

    a = request.getfixturevalue(fixture)
    d = a.to_dict()
    assert TOP_KEYS <= set(d) <= TOP_KEYS | {"estimated_set"}
    assert ("estimated_set" in d) == (a.estimated is not None)
    assert d["version"] == __version__ and d["seed"] == 0 and d["reach_L"] == pytest.approx(a.experiment.model.reach)
    assert d["notes"] == a.notes and d["warnings"] == a.warnings
    assert d["complete_rank"] >= d["rank"] and isinstance(d["missing_directions"], list)
    for p in d["parameters"]:
        extra = set(p) - ROW_KEYS
        assert ROW_KEYS <= set(p) and extra <= {"finite_check", "rounding_note", "known_value", "if_free"}
        if p["status"] == "known":  # the known value, and the row it would have were it unknown
            assert isinstance(p["known_value"], float)
        assert "profile_flat" not in p and p["finite_moves"] in (None, "identified", "absorbed")
        assert p["estimated"] == (p["name"] in d.get("estimated_set", {}).get("parameters", []))
    known = {p["name"]: p for p in d["parameters"] if p["status"] == "known"}
    if fixture in ("fixed_point", "closed_loop"):  # the rod d6 is the known length
        assert set(known) == {"d6"} and known["d6"]["if_free"]["status"] == "combination"
        assert d["known"] == {"d6": pytest.approx(0.1)}
    else:
        assert not known
    assert d["rank"] == sum(p["status"] == "identifiable" for p in d["parameters"])
    assert (d["robot"], d["method"], d["poses"]) == (a.robot, a.method, a.poses)
    json.dumps(d, allow_nan=False)  # plain JSON types only


def test_same_seed_same_json_bytes(tmp_path):
    outs = [tmp_path / "a.json", tmp_path / "b.json"]
    for out in outs:
        assert main(["analyze", "puma560", "--method", "fixed-point", "--seed", "0", "--format", "json",
                     "--output", str(out)]) == 0
    assert outs[0].read_bytes() == outs[1].read_bytes()
    doc = json.loads(outs[0].read_text())
    assert doc["rank"] == 15 and doc["poses"] == 32


@pytest.mark.parametrize("s", [1e-3, 1e3])
def test_a_similar_robot_has_the_same_scaled_analysis_compliance_included(s):
    """The one column-scaling rule (`Unit.scale`): a geometrically similar robot (every length
    ×s, joint values of prismatic joints ×s) gives the same scaled singular values and statuses,
    also with compliance on (a compliance column is ∂x/∂θ·τ, ×s² in SI; its unit 1/L takes that
    out, where the earlier per-copy rule of scaling it by 1 left a factor s)."""
    from robots import joint_scale, scaled

    robot = load_robot("puma560").with_families(Family.COMPLIANCE)
    big = scaled(robot, s)
    Q = experiment(robot, "position", seed=3).Q
    a = analyze(robot, "position", poses=Q, profiles=False)
    b = analyze(big, "position", poses=Q * joint_scale(robot, s), profiles=False)
    assert statuses(a) == statuses(b) and a.rank == b.rank
    np.testing.assert_allclose(b.singular_values, a.singular_values, rtol=1e-9, atol=1e-12 * a.singular_values[0])
