"""Robot files: bad input gives exit status 2 and one stderr line naming file and field;
`identify robots` and `identify show` print what the notes expect."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from kinident import fk, load_robot
from kinident.io import builtin_names
from cli_helpers import run

GOOD_ROW = "{type: R, alpha: 0, a: 0.1, d: 0, theta: 0}"


def doc(joints: str = f"  - {GOOD_ROW}\n  - {{type: R, alpha: 90, a: 0.2, d: 0.05, theta: 0}}\n",
        head: str = "name: t\nconvention: mdh\n", tail: str = "") -> str:
    return f"{head}joints:\n{joints}{tail}"


# (id, file text, text the one error line must contain besides the file name)
BAD_FILES = [
    ("invalid-yaml", "name: t\njoints: [\n  - {type: R, alpha: 0\n", ["invalid YAML", "line"]),
    ("missing-field", doc(joints=f"  - {GOOD_ROW}\n  - {{type: R, a: 0.2, d: 0, theta: 0}}\n"),
     ["joints[1].alpha", "missing"]),
    ("non-numeric", doc(joints="  - {type: R, alpha: 0, a: abc, d: 0, theta: 0}\n"), ["joints[0].a", "not a number"]),
    ("nan", doc(joints="  - {type: R, alpha: 0, a: 0, d: .nan, theta: 0}\n"), ["joints[0].d", "finite"]),
    ("inf", doc(joints="  - {type: R, alpha: 0, a: 0, d: 0, theta: .inf}\n"), ["joints[0].theta", "finite"]),
    ("minus-inf", doc(joints="  - {type: R, alpha: -.inf, a: 0, d: 0, theta: 0}\n"), ["joints[0].alpha", "finite"]),
    ("unknown-convention", doc(head="name: t\nconvention: craig\n"), ["convention", "craig"]),
    ("unknown-joint-type", doc(joints="  - {type: X, alpha: 0, a: 0, d: 0, theta: 0}\n"), ["joints[0].type", "'X'"]),
    ("unknown-length-unit", doc(head="name: t\nunits: {length: cm, angle: deg}\n"), ["units.length", "cm"]),
    ("unknown-angle-unit", doc(head="name: t\nunits: {angle: grad}\n"), ["units.angle", "grad"]),
    ("reversed-limits", doc(joints="  - {type: R, alpha: 0, a: 0, d: 0, theta: 0, limits: [90, -90]}\n"),
     ["joints[0].limits", "reversed"]),
    ("empty-joint-list", "name: t\nconvention: mdh\njoints: []\n", ["joints", "non-empty"]),
    ("missing-joints", "name: t\nconvention: mdh\n", ["joints", "missing"]),
    ("unknown-joint-field", doc(joints="  - {type: R, alpah: 0, a: 0, d: 0, theta: 0}\n"),
     ["joints[0].alpah", "unknown field"]),
    ("limits-not-a-pair", doc(joints="  - {type: R, alpha: 0, a: 0, d: 0, theta: 0, limits: [1]}\n"),
     ["joints[0].limits"]),
    ("tool-xyz-length", doc(tail="tool: {xyz: [0, 0]}\n"), ["tool.xyz"]),
    ("beta-outside-hayati", doc(joints="  - {type: R, alpha: 0, a: 0, beta: 0, theta: 0}\n"), ["joints[0].beta"]),
    ("not-a-mapping", "- 1\n- 2\n", ["expected a mapping"]),
    # Once known failures in kinident/robot_file.py, fixed since: kept as regression tests.
    pytest.param("unknown-top-level-field", doc(head="name: t\nconvension: dh\n"), ["convension", "unknown field"],
                 id="unknown-top-level-field"),
    pytest.param("configurations-not-a-mapping", doc(tail="configurations: [0, 0]\n"), ["configurations"],
                 id="configurations-not-a-mapping"),
    pytest.param("control-character", "name: t\x07\njoints: []\n", ["invalid YAML"],
                 id="control-character"),
    # Ambiguity: a key given twice (YAML would keep the last one quietly).
    ("duplicate-top-key", doc(head="name: t\nconvention: mdh\nconvention: dh\n"), ["line 3", "'convention'", "twice"]),
    ("duplicate-joint-key", doc(joints="  - {type: R, alpha: 0, a: 0.1, a: 0.2, d: 0, theta: 0}\n"), ["'a'", "twice"]),
    ("duplicate-block-key", "name: t\njoints:\n  - type: R\n    alpha: 0\n    a: 0\n    d: 0\n    theta: 0\n"
     "    theta: 5\n", ["line 8", "'theta'", "twice"]),
    # Absurd magnitudes: refused with the bound, naming the field, without numpy warnings.
    ("length-1e308", doc(joints="  - {type: R, alpha: 0, a: 1e308, d: 0, theta: 0}\n"), ["joints[0].a", "beyond"]),
    ("length-huge-int", doc(joints=f"  - {{type: R, alpha: 0, a: {10 ** 400}, d: 0, theta: 0}}\n"), ["joints[0].a"]),
    ("angle-1e308", doc(joints="  - {type: R, alpha: 1e308, a: 0, d: 0, theta: 0}\n"), ["joints[0].alpha", "beyond"]),
    ("limits-1e308", doc(joints="  - {type: R, alpha: 0, a: 0, d: 0, theta: 0, limits: [-1e308, 1e308]}\n"),
     ["joints[0].limits[0]", "beyond"]),
    ("mm-beyond", doc(head="name: t\nunits: {length: mm}\n", joints="  - {type: R, alpha: 0, a: 2e6, d: 0, theta: 0}\n"),
     ["joints[0].a", "mm"]),
    ("tool-1e308", doc(tail="tool: {xyz: [0, 0, 1e308]}\n"), ["tool.xyz[2]", "beyond"]),
    ("configuration-1e308", doc(tail="configurations: {a: [1e308, 0]}\n"), ["configurations.a[0]", "beyond"]),
    ("gain-zero", doc(joints="  - {type: R, alpha: 0, a: 0, d: 0, theta: 0, gain: 0}\n"), ["joints[0].gain"]),
    ("too-many-joints", "name: t\njoints:\n" + "  - {type: R, alpha: 0, a: 0.1, d: 0, theta: 0}\n" * 101,
     ["joints", "at most 100"]),
    # The defaults section.
    ("defaults-unknown-key", doc(tail="defaults: {pint: [0, 0, 0]}\n"), ["pint", "unknown field"]),
    ("defaults-point-short", doc(tail="defaults: {point: [0.1, 0.2]}\n"), ["defaults.point"]),
    ("defaults-plane-zero-normal", doc(tail="defaults: {plane: [0, 0, 0, 0.3]}\n"), ["defaults.plane", "normal"]),
    ("defaults-one-rod", doc(tail="defaults: {rods: [0.1]}\n"), ["defaults.rods"]),
    ("defaults-equal-rods", doc(tail="defaults: {rods: [0.1, 0.1]}\n"), ["defaults.rods", "different"]),
    ("defaults-negative-rod", doc(tail="defaults: {rod: -0.1}\n"), ["defaults.rod"]),
    ("defaults-point-1e308", doc(tail="defaults: {point: [1e308, 0, 0]}\n"), ["defaults.point[0]", "beyond"]),
]


def assert_one_line_error(code, out, err, must_contain):
    assert code == 2, err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert lines[0].startswith("identify show: error: "), lines[0]
    for text in must_contain:
        assert text in lines[0], lines[0]
    assert out == ""


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize("name, text, must_contain",
                         [p if hasattr(p, "marks") else pytest.param(*p, id=p[0]) for p in BAD_FILES])
def test_bad_file_exit_2_one_line(tmp_path, capsys, name, text, must_contain):
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    code, out, err = run(["show", str(path)], capsys)
    assert_one_line_error(code, out, err, [str(path), *must_contain])


@pytest.mark.filterwarnings("error")
def test_bytes_that_are_not_utf8(tmp_path, capsys):
    path = tmp_path / "latin1.yaml"
    path.write_bytes("name: t\u00e9\njoints:\n  - {type: R, alpha: 0, a: 0.1, d: 0, theta: 0}\n".encode("latin-1"))
    code, out, err = run(["show", str(path)], capsys)
    assert_one_line_error(code, out, err, [str(path), "not UTF-8"])


def test_a_bom_is_accepted(tmp_path, capsys):
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + doc().encode())
    code, out, err = run(["show", str(path)], capsys)
    assert code == 0 and err == ""


def test_defaults_are_read_in_the_file_units_and_used(tmp_path):
    text = doc(head="name: t\nunits: {length: mm, angle: deg}\n",
               tail="defaults: {point: [600, -400, 300], plane: [0, 0, 2, 300], rods: [100, 70], rod: 50,\n"
                    "           placement: [90, 500, 0, 200], handle: 50, points: [[1, 2, 3], [4, 5, 6]]}\n")
    (tmp_path / "d.yaml").write_text(text)
    r = load_robot(str(tmp_path / "d.yaml"))
    assert r.defaults["point"] == pytest.approx((0.6, -0.4, 0.3), abs=1e-15)
    assert r.defaults["plane"] == pytest.approx((0.0, 0.0, 2.0, 0.3), abs=1e-15)  # the normal is unitless
    assert r.defaults["rods"] == pytest.approx((0.1, 0.07)) and r.defaults["rod"] == pytest.approx(0.05)
    assert r.defaults["placement"] == pytest.approx((math.pi / 2, 0.5, 0.0, 0.2))
    assert r.defaults["handle"] == pytest.approx(0.05)
    np.testing.assert_allclose(r.defaults["points"], [[1e-3, 2e-3, 3e-3], [4e-3, 5e-3, 6e-3]], rtol=1e-15)


def test_puma560_declares_the_reference_settings():
    d = load_robot("puma560").defaults
    assert d["point"] == (0.6, -0.4, 0.3)
    assert d["points"] == ((0.6, -0.4, 0.3), (0.5, 0.3, -0.2))
    assert d["placement"] == pytest.approx((math.pi / 2, 0.5, 0.0, 0.2))


def test_unknown_robot_name(capsys):
    code, out, err = run(["show", "no-such-robot"], capsys)
    assert_one_line_error(code, out, err, ["no-such-robot", "unknown robot", "puma560"])


def test_missing_file(tmp_path, capsys):
    path = tmp_path / "absent.yaml"
    code, out, err = run(["show", str(path)], capsys)
    assert_one_line_error(code, out, err, [str(path), "no such file"])


def test_mm_deg_file_equals_m_rad_file(tmp_path):
    mm = """name: t
convention: dh
units: {length: mm, angle: deg}
joints:
  - {type: R, a: 150, d: 400, alpha: 90, theta: 10, limits: [-170, 170]}
  - {type: P, a: 20, d: 100, alpha: -90, theta: 30, limits: [0, 250]}
  - {type: R, a: 0, d: 60, alpha: 45, theta: -15}
base: {xyz: [100, -200, 300], rpy: [10, 20, 30]}
tool: {xyz: [0, 0, 120], rpy: [0, 90, 0]}
configurations:
  home: [90, 50, -45]
"""
    r = math.radians
    si = f"""name: t
convention: dh
units: {{length: m, angle: rad}}
joints:
  - {{type: R, a: 0.15, d: 0.4, alpha: {r(90)!r}, theta: {r(10)!r}, limits: [{r(-170)!r}, {r(170)!r}]}}
  - {{type: P, a: 0.02, d: 0.1, alpha: {r(-90)!r}, theta: {r(30)!r}, limits: [0.0, 0.25]}}
  - {{type: R, a: 0.0, d: 0.06, alpha: {r(45)!r}, theta: {r(-15)!r}}}
base: {{xyz: [0.1, -0.2, 0.3], rpy: [{r(10)!r}, {r(20)!r}, {r(30)!r}]}}
tool: {{xyz: [0.0, 0.0, 0.12], rpy: [0.0, {r(90)!r}, 0.0]}}
configurations:
  home: [{r(90)!r}, 0.05, {r(-45)!r}]
"""
    (tmp_path / "mm.yaml").write_text(mm)
    (tmp_path / "si.yaml").write_text(si)
    a, b = load_robot(str(tmp_path / "mm.yaml")), load_robot(str(tmp_path / "si.yaml"))
    np.testing.assert_allclose(a.values, b.values, rtol=0, atol=1e-15)
    np.testing.assert_allclose(a.limits, b.limits, rtol=0, atol=1e-15)
    np.testing.assert_allclose(a.configurations["home"], b.configurations["home"], rtol=0, atol=1e-15)
    rng = np.random.default_rng(5)
    Q = np.vstack([np.array(a.configurations["home"]), rng.uniform(a.limits[:, 0], a.limits[:, 1], (20, 3))])
    np.testing.assert_allclose(fk(a, Q), fk(b, Q), rtol=0, atol=1e-12)
    assert a.all_parameter_names == b.all_parameter_names


EXPECTED_DOF = {"fourbar": 4, "planar3r": 3, "puma560": 6, "puma560-dh": 6, "scara": 4, "stanford": 6,
                "ur10": 6, "ur5": 6}


def table_rows(text: str) -> list[list[str]]:
    return [[c.strip() for c in line.strip().strip("|").split("|")] for line in text.splitlines()
            if line.startswith("|") and not line.startswith("|---")]


def test_robots_lists_every_builtin_with_its_dof(capsys):
    code, out, err = run(["robots"], capsys)
    assert code == 0 and err == ""
    rows = table_rows(out)
    head, body = rows[0], rows[1:]
    col = {h: k for k, h in enumerate(head)}
    dof = {r[col["name"]]: int(r[col["DOF"]]) for r in body}
    assert sorted(dof) == builtin_names()
    assert set(EXPECTED_DOF) <= set(dof)
    for name, n in dof.items():
        assert n == load_robot(name).n
        if name in EXPECTED_DOF:
            assert n == EXPECTED_DOF[name], name


def test_show_puma560_prints_the_notes_table(capsys):
    code, out, err = run(["show", "puma560"], capsys)
    assert code == 0 and err == ""
    rows = table_rows(out)
    head, body = rows[0], rows[1:]
    col_alpha = next(k for k, h in enumerate(head) if h.startswith("α"))
    col_a = next(k for k, h in enumerate(head) if h.startswith("a_"))
    col_d = next(k for k, h in enumerate(head) if h.startswith("d_"))
    by_row = {int(r[0]): r for r in body}
    assert sorted(by_row) == [1, 2, 3, 4, 5, 6]
    alpha = {i: float(r[col_alpha]) for i, r in by_row.items()}
    a = {i: float(r[col_a]) for i, r in by_row.items()}
    d = {i: float(r[col_d]) for i, r in by_row.items()}
    # Craig's MDH PUMA as in the reference tables: α1 = −90 (row 2), a2 = 0.4318 (row 3), d4 = 0.4318 (row 4)
    assert alpha == {1: 0, 2: -90, 3: 0, 4: -90, 5: 90, 6: -90}
    assert a == {1: 0, 2: 0, 3: 0.4318, 4: 0.1254, 5: 0, 6: 0}
    assert d == {1: 0, 2: 0, 3: 0.0203, 4: 0.4318, 5: 0, 6: 0}


def test_show_with_convention_conversion(capsys):
    code, out, err = run(["show", "ur5", "--convention", "hayati"], capsys)
    assert code == 0 and err == ""
    assert "β2" in out and "β3" in out  # Markdown names parameters by their table symbols
    code, out, err = run(["show", "ur5", "--convention", "hayati", "--format", "json"], capsys)
    names = [p["name"] for p in json.loads(out)["parameters"]]
    assert "beta2" in names and "beta3" in names and "d3" not in names  # JSON by their code names
