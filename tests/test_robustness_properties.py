"""Invariants of the readers, writers and checks, with hypothesis: a poses file reads back
exactly what was written, in any row order; ASCII output is ASCII whatever the text; the pose
check does not depend on the robot file's units."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kinident import experiment
from kinident.io import poses_csv, read_poses, robot_from_dict, to_ascii
from kinident.io.text import ASCII, ascii_json

finite = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False, allow_infinity=False)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.lists(finite, min_size=3, max_size=3), min_size=1, max_size=20), st.randoms(use_true_random=False))
def test_a_poses_file_reads_back_exactly_in_any_order(tmp_path_factory, rows, rnd):
    Q = np.array(rows, dtype=float)
    order = list(range(len(rows)))
    rnd.shuffle(order)
    path = tmp_path_factory.mktemp("p") / "p.csv"
    path.write_text(poses_csv(Q[order]))
    back, _ = read_poses(str(path), 3)
    assert np.array_equal(back, Q[order] + 0.0)  # 17 digits: the same floats (and no -0.0)


text = st.text(alphabet=st.sampled_from(list(ASCII) + list("abc |-_()0123456789\n,.")), max_size=200)


@settings(max_examples=60, deadline=None)
@given(text)
def test_ascii_output_is_ascii(s):
    out = to_ascii(s)
    assert out.isascii()
    assert out.count("\n") == s.count("\n")


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["○", "●", "◎", "×", "α5", "θ", "a"]), finite), max_size=8))
def test_ascii_json_keeps_the_data(items):
    import json

    doc = json.dumps([{"mark": m, "v": v} for m, v in items], indent=2, ensure_ascii=False)
    out = ascii_json(doc)
    assert out.isascii() and json.loads(out) == json.loads(doc)


def test_markdown_tables_stay_aligned_in_ascii():
    md = "| P | Status |\n|---|---|\n| α5 | ● weak |\n| θ1 | ○ identifiable |\n"
    out = to_ascii(md).splitlines()
    assert len({len(line) for line in out}) == 1 and out[2].startswith("| alpha5 | * weak ")


ARM = {"name": "arm", "convention": "mdh", "units": {"length": "m", "angle": "deg"}, "joints": [
    {"type": "R", "alpha": 0, "a": 0, "d": 0.4, "theta": 0},
    {"type": "R", "alpha": -90, "a": 0.05, "d": 0, "theta": 0},
    {"type": "R", "alpha": 0, "a": 0.4, "d": 0, "theta": 0},
    {"type": "R", "alpha": -90, "a": 0.03, "d": 0.35, "theta": 0},
    {"type": "R", "alpha": 90, "a": 0, "d": 0, "theta": 0},
    {"type": "R", "alpha": -90, "a": 0, "d": 0, "theta": 0}]}


def _mm(doc):
    out = {**doc, "units": {"length": "mm", "angle": "deg"}}
    out["joints"] = [{k: (1e3 * v if k in ("a", "d") else v) for k, v in j.items()} for j in doc["joints"]]
    return out


@settings(max_examples=8, deadline=None)
@given(st.floats(min_value=1e-5, max_value=1e-3), st.integers(min_value=0, max_value=3))
def test_the_pose_check_does_not_depend_on_the_files_units(tmp_path_factory, noise, seed):
    m, mm = robot_from_dict(ARM, "m.yaml"), robot_from_dict(_mm(ARM), "mm.yaml")
    exp = experiment(m, "fixed-point", {"point": "0.5,0.1,0.3"}, poses=8, seed=seed)
    Q = exp.Q + np.random.default_rng(seed).normal(scale=noise, size=exp.Q.shape)
    folder = tmp_path_factory.mktemp("u")
    path = folder / "p.csv"
    path.write_text(poses_csv(Q))
    warned = [experiment(r, "fixed-point", {"point": "0.5,0.1,0.3"}, poses_file=str(path)).warnings for r in (m, mm)]
    assert len(warned[0]) == len(warned[1]) == 1
    size = [float(w[0].split("off by up to ")[1].split(" mm")[0]) for w in warned]
    assert math.isclose(size[0], size[1], rel_tol=1e-6)


def test_the_ascii_marks_are_the_statuses_own():
    from kinident.analysis import Status

    for status in Status:
        assert to_ascii(status.mark) == status.ascii_mark
