"""The chosen poses in measuring order (issue 17, section 6): a short joint-space tour from
home that never changes the chosen set, its figures or its determinism, and reports its length
as a hand computation from the poses and the joints' velocity limits gives it."""
from __future__ import annotations

import itertools
import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import kinident
from kinident.design.tour import IMPROVE, JointMetric, nearest_neighbour, path_length, tour

from cli_helpers import run

FIXTURES = Path(__file__).parent / "fixtures"
UR5_URDF = str(FIXTURES / "ur5.urdf")
UR5_27 = [UR5_URDF, "--tip", "marker", "--method", "position", "--base", "free", "--tool", "free"]
REL = 1e-12  # a sum of a few dozen moves recomputed in another order: rounding only


def hand_length(Q, home, speeds) -> float:
    """Σ over moves of max_j |Δq_j| / v_j, from home through Q in its order."""
    total, at = 0.0, np.asarray(home, dtype=float)
    for q in Q:
        total += max(abs(a - b) / v for a, b, v in zip(q, at, speeds))
        at = q
    return total


@st.composite
def pose_sets(draw):
    m, n = draw(st.integers(1, 9)), draw(st.integers(1, 4))
    vals = st.floats(-3, 3, allow_nan=False, allow_infinity=False)
    Q = np.array(draw(st.lists(st.lists(vals, min_size=n, max_size=n), min_size=m, max_size=m)))
    home = np.array(draw(st.lists(vals, min_size=n, max_size=n)))
    w = np.array(draw(st.lists(st.floats(0.1, 10), min_size=n, max_size=n)))
    return Q, home, JointMetric(w, "s", "test")


@settings(max_examples=80, deadline=None)
@given(pose_sets())
def test_the_tour_is_a_permutation_no_longer_than_the_given_order_and_2_opt_optimal(case):
    Q, home, metric = case
    order = tour(Q, home, metric)
    assert sorted(order.tolist()) == list(range(len(Q)))
    length = path_length(Q, order, home, metric)
    assert math.isclose(length, hand_length(Q[order], home, 1.0 / metric.weights), rel_tol=REL, abs_tol=1e-300)
    assert length <= path_length(Q, np.arange(len(Q)), home, metric)
    assert length <= path_length(Q, nearest_neighbour(Q, home, metric), home, metric) * (1 + REL)
    # no single 2-opt move (reverse order[i..j]) shortens it by more than the stated threshold
    for i, j in itertools.combinations_with_replacement(range(len(Q)), 2):
        trial = order.copy()
        trial[i:j + 1] = trial[i:j + 1][::-1]
        assert path_length(Q, trial, home, metric) >= length - IMPROVE * length - 1e-15
    assert np.array_equal(order, tour(Q, home, metric))  # deterministic


def test_small_tours_are_close_to_the_best_path():
    """Against every permutation (brute force, 7 poses): 2-opt from two starts is a heuristic;
    on these random sets it stays within 10 % of the optimum (a loose, stated bound)."""
    rng = np.random.default_rng(7)
    metric = JointMetric(np.ones(3), "rad", "test")
    for _ in range(20):
        Q, home = rng.uniform(-2, 2, (7, 3)), np.zeros(3)
        best = min(path_length(Q, p, home, metric) for p in itertools.permutations(range(7)))
        assert path_length(Q, tour(Q, home, metric), home, metric) <= 1.10 * best


def _velocities(path: str, names) -> list[float]:
    root = ET.parse(path).getroot()
    v = {j.get("name"): float(j.find("limit").get("velocity")) for j in root.findall("joint") if j.find("limit") is not None}
    return [v[nm] for nm in names]


def test_the_tour_keeps_the_set_and_its_figures_and_reports_a_hand_checked_length(capsys):
    base = ["poses", *UR5_27, "--count", "14", "--candidates", "300", "--noise", "20um", "--format", "json"]
    code, out, err = run(base, capsys)
    assert code == 0, err
    code2, out2, err2 = run([*base, "--pose-order", "selection"], capsys)
    assert code2 == 0, err2
    t, s = json.loads(out), json.loads(out2)
    assert sorted(t["chosen"]) == s["chosen"] == sorted(s["chosen"])  # the same set; selection: ascending
    assert t["chosen"] != s["chosen"]
    for key in ("indices", "d_efficiency", "d_efficiency_certified", "rank", "predicted_accuracy",
                "continuous_logdet", "random_median"):
        assert t[key] == s[key], key
    assert [p["candidate"] for p in t["poses"]] == t["chosen"]
    assert t["order"] == "tour" and s["order"] == "selection"
    assert t["tour"]["unit"] == "s" and t["tour"]["home"] == "zeros"  # a URDF has no named configuration
    assert t["tour"]["length"] < t["tour"]["length_selection_order"] == s["tour"]["length"]
    speeds = _velocities(UR5_URDF, ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                                    "wrist_2_joint", "wrist_3_joint"])
    for d in (t, s):
        Q = np.array([p["q"] for p in d["poses"]])
        assert math.isclose(d["tour"]["length"], hand_length(Q, np.zeros(6), speeds), rel_tol=REL)
    assert run(base, capsys) == (code, out, err)  # the same bytes again


def test_home_is_the_robot_files_first_configuration_and_without_all_speeds_the_metric_is_radians(tmp_path,
                                                                                                    capsys):
    robot = tmp_path / "arm.yaml"
    robot.write_text("name: arm\nconvention: mdh\nunits: {length: m, angle: deg}\njoints:\n"
                     "  - {type: R, alpha: 0, a: 0, d: 0.3, theta: 0, limits: [-170, 170], velocity: 90}\n"
                     "  - {type: R, alpha: -90, a: 0.05, d: 0, theta: 0, limits: [-90, 150]}\n"
                     "  - {type: P, alpha: -90, a: 0.4, d: 0, theta: 0, limits: [0.1, 0.5]}\n"
                     "tool: {xyz: [0.1, 0, 0]}\nconfigurations:\n  park: [10, 20, 0.2]\n  zero: [0, 0, 0.1]\n")
    code, out, err = run(["poses", str(robot), "--method", "position", "--count", "8", "--candidates", "200",
                          "--format", "json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["tour"]["home"] == "park" and d["tour"]["unit"] == "rad"
    L = kinident.load_robot(str(robot)).reach
    Q = np.array([p["q"] for p in d["poses"]])
    home = [math.radians(10), math.radians(20), 0.2]
    assert math.isclose(d["tour"]["length"], hand_length(Q, home, [1.0, 1.0, L]), rel_tol=REL)
    md = run(["poses", str(robot), "--method", "position", "--count", "8", "--candidates", "200"], capsys)[1]
    assert "measuring order: a joint-space tour from home park" in md


def test_the_poses_file_is_written_in_measuring_order(tmp_path, capsys):
    f = tmp_path / "p.csv"
    code, out, err = run(["poses", "puma560", "--method", "fixed-point", "--count", "10", "--candidates", "150",
                          "--poses-out", str(f), "--format", "json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    Q = np.genfromtxt(f, delimiter=",", skip_header=1)
    assert np.array_equal(Q, np.array([p["q"] for p in d["poses"]]))
    sel = kinident.select_poses("puma560", "fixed-point", count=10, poses=150)
    assert np.array_equal(sel.experiment.Q, Q) and sel.indices.tolist() == d["chosen"]
    assert kinident.select_poses("puma560", "fixed-point", count=10, poses=150, order="selection").indices.tolist() \
        == sorted(d["chosen"])


def test_a_browser_shows_the_cell_and_the_measuring_order(tmp_path):
    """The HTML page of a selection in a cell, rendered by headless Chromium (skipped without
    one, as tests/test_html.py is): the settings list shows the cell and the tour."""
    import re

    from test_html import _browser, _run

    from kinident.report import render

    browser = _browser()
    sel = kinident.select_poses("ur5", "position", count=8, poses=200, limits="q1=-90:90",
                                workspace=["z>=0.05", "ball:0,0,0,0.9"])
    page = tmp_path / "poses.html"
    page.write_text(render(sel, "html"))
    dom = _run(browser, tmp_path, "--window-size=1280,2000", "--dump-dom", page.as_uri())
    items = [re.sub(r"<[^>]+>", "", li) for li in re.findall(r"<li>(.*?)</li>", dom, re.S)]
    assert any(li.startswith("candidates: 200 random valid poses (seed 0) within the cell (joint limits q1 "
                             "[-90, 90]°") for li in items), items
    order = [li for li in items if li.startswith("measuring order: a joint-space tour from home qz")]
    assert len(order) == 1 and f"{sel.tour['length']:.6g} s against" in order[0]
