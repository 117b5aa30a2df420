"""URDF robots out (kinident/io/urdf_out.py) and `identify convert`.

A calibrated robot (here: every placement and offset perturbed, standing in for a
calibration) written back into its URDF: yourdfpy's FK of the written file equals the robot's
to 1e-9 m (the brief's bound; rounding gives ~1e-15), and everything but the moving joints'
origins is untouched. A robot from a DH/MDH/Hayati file written as a new URDF, and converted to
YAML rows, reads back with the same FK to 1e-12.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import yaml

pytest.importorskip("yourdfpy")

import kinident  # noqa: E402
from kinident import fk  # noqa: E402
from kinident.cli import main  # noqa: E402
from kinident.errors import InputError  # noqa: E402
from kinident.io import (calibrated_urdf, load_urdf, robot_from_dict, robot_urdf, urdf_fk,  # noqa: E402
                         write_calibrated_urdf)
from kinident.model import Family  # noqa: E402
from kinident.model.rotations import frame_matrix  # noqa: E402

FIXTURES = Path(__file__).parent / "fixtures"
ARM = str(FIXTURES / "arm6r.urdf")
UR5 = str(FIXTURES / "ur5.urdf")
CAL_ATOL = 1e-9  # m, and for rotation entries
FK_ATOL = 1e-12


def perturbed(robot, size=1e-3, seed=0):
    """Every placement and offset moved by ±size (m or rad): a stand-in for a calibration."""
    rng = np.random.default_rng(seed)
    names = [p.name for p in robot.active_parameters if p.family not in (Family.BASE, Family.TOOL)]
    return robot.with_values({nm: robot.nominal()[nm] + size * rng.choice([-1.0, 1.0]) for nm in names})


def random_q(robot, count=100, seed=1):
    lim = robot.limits
    return np.random.default_rng(seed).uniform(lim[:, 0], lim[:, 1], (count, robot.n))


def _elements(path_or_text):
    text = Path(path_or_text).read_text() if not str(path_or_text).lstrip().startswith("<") else path_or_text
    return ET.fromstring(text)


@pytest.mark.parametrize("path, tip, root", [(ARM, "tool0", None), (ARM, "finger_left", "link2"),
                                             (UR5, "marker", None)])
def test_calibrated_urdf_reproduces_the_calibrated_fk(tmp_path, path, tip, root):
    nominal = load_urdf(path, tip, root)
    cal = perturbed(nominal)
    out = tmp_path / "cal.urdf"
    write_calibrated_urdf(path, cal, out, tip, root)
    Q = random_q(cal)
    np.testing.assert_allclose(urdf_fk(out, Q, tip, root), fk(cal, Q), rtol=0, atol=CAL_ATOL)
    assert np.abs(urdf_fk(out, Q, tip, root) - fk(cal, Q)).max() < 1e-13  # in fact to rounding
    # read back, it is the same robot up to the offsets (folded into the origins)
    again = load_urdf(out, tip, root)
    np.testing.assert_allclose(fk(again, Q), fk(cal, Q), rtol=0, atol=FK_ATOL)


def test_everything_but_the_moving_joints_origins_is_untouched(tmp_path):
    nominal = load_urdf(ARM, "tool0")
    out = tmp_path / "cal.urdf"
    write_calibrated_urdf(ARM, perturbed(nominal), out, "tool0")
    before, after = _elements(ARM), _elements(out)
    moving = {j.name for j in nominal.joints}

    def canon(root, skip_origins):
        items = []
        for el in root.iter():
            if el.tag == "origin" and skip_origins(el):
                continue
            items.append((el.tag, sorted(el.attrib.items()), (el.text or "").strip()))
        return items

    origin_of = {}
    for j in before.findall("joint") + after.findall("joint"):
        o = j.find("origin")
        if o is not None:
            origin_of[id(o)] = j.get("name")
    changed = lambda el: origin_of.get(id(el)) in moving  # noqa: E731
    assert canon(before, changed) == canon(after, changed)  # links, inertias, meshes, limits, transmission
    for name in moving:
        assert before.find(f"joint[@name='{name}']/origin").attrib != after.find(f"joint[@name='{name}']/origin").attrib
    for name in ("mount", "elbow_fixed", "flange_fixed", "tool_fixed", "camera_fixed"):
        assert before.find(f"joint[@name='{name}']/origin").attrib == after.find(f"joint[@name='{name}']/origin").attrib
    assert "A generic 6R arm" in out.read_text()  # comments kept
    assert after.find("joint[@name='j1']/limit").attrib == {"lower": "-3.0", "upper": "3.0", "effort": "100",
                                                              "velocity": "2"}


def test_unchanged_robot_keeps_every_origin():
    text = calibrated_urdf(ARM, load_urdf(ARM, "tool0"), "tool0")
    before, after = _elements(ARM), _elements(text)
    for j in before.findall("joint"):
        o, o2 = j.find("origin"), after.find(f"joint[@name='{j.get('name')}']/origin")
        assert (o is None and o2 is None) or o.attrib == o2.attrib


def test_tool_and_base_are_written_only_when_asked(tmp_path):
    nominal = load_urdf(UR5, "marker").with_families(Family.BASE, Family.TOOL)
    cal = perturbed(nominal).with_values({"tool_x": 0.06, "tool_z": 0.03, "base_x": 0.2, "base_yaw": 0.1})
    Q = random_q(cal)
    plain = tmp_path / "plain.urdf"
    write_calibrated_urdf(UR5, cal, plain, "marker")
    expected = fk(cal.with_values({"tool_x": nominal.tool_xyz[0], "tool_z": nominal.tool_xyz[2], "base_x": 0.0,
                                   "base_yaw": 0.0}), Q)
    np.testing.assert_allclose(urdf_fk(plain, Q, "marker"), expected, rtol=0, atol=CAL_ATOL)
    full = tmp_path / "full.urdf"
    write_calibrated_urdf(UR5, cal, full, "marker", tool=True, base=True)
    np.testing.assert_allclose(urdf_fk(full, Q, "marker"), fk(cal, Q), rtol=0, atol=CAL_ATOL)
    # the tool went into the last fixed joint before the tip, the base into the first moving joint
    root = _elements(full)
    assert root.find("joint[@name='tool0-marker_fixed_joint']/origin").get("xyz") != "0.05 0.03 0.02"
    assert root.find("joint[@name='world_joint']/origin").get("xyz") == "0.0 0.0 0.0"


@pytest.mark.parametrize("convention", ["mdh", "hayati", "dh"])
@pytest.mark.parametrize("path, tip", [(UR5, "marker"), (ARM, "tool0")])
def test_calibrated_rows_go_back_into_the_urdf(tmp_path, convention, path, tip):
    """A robot calibrated in rows (--convention): every row parameter perturbed, the URDF's links
    follow the rows' joint axes, and the written file has the calibrated FK."""
    nominal = load_urdf(path, tip)
    rows = kinident.convert(nominal, convention).with_families(Family.BASE, Family.TOOL)
    cal = perturbed(rows, seed=3)
    out = tmp_path / "cal.urdf"
    write_calibrated_urdf(path, cal, out, tip)
    Q = random_q(nominal)
    np.testing.assert_allclose(urdf_fk(out, Q, tip), fk(cal, Q), rtol=0, atol=CAL_ATOL)
    # the base (tracker) and the tool's own parameters (marker) only when asked
    moved = cal.with_values({"tool_x": cal.tool_xyz[0] + 0.01, "base_yaw": 0.2})
    write_calibrated_urdf(path, moved, out, tip)
    np.testing.assert_allclose(urdf_fk(out, Q, tip), fk(cal, Q), rtol=0, atol=CAL_ATOL)
    write_calibrated_urdf(path, moved, out, tip, tool=True, base=True)
    np.testing.assert_allclose(urdf_fk(out, Q, tip), fk(moved, Q), rtol=0, atol=CAL_ATOL)


def test_calibrated_urdf_rejects_another_robot():
    from kinident.model.conventions import mdh_to_hayati

    other = mdh_to_hayati(kinident.convert(load_urdf(UR5, "marker"), "mdh"), joints=[3])  # β at row 3 only
    with pytest.raises(InputError, match="rows are not those"):
        calibrated_urdf(UR5, other, "marker")
    with pytest.raises(InputError, match="gains"):
        calibrated_urdf(ARM, load_urdf(ARM, "tool0").with_families(Family.GAIN).with_values({"k2": 1.01}), "tool0")
    with pytest.raises(InputError, match="the URDF's chain"):
        calibrated_urdf(ARM, load_urdf(ARM, "camera_link"), "tool0")
    with pytest.raises(InputError, match="no fixed joint"):  # DH's a_n moves the tip; nothing to hold it
        rows = kinident.convert(load_urdf(ARM, "finger_left"), "dh")
        calibrated_urdf(ARM, rows.with_values({"a7": rows.joints[-1].a + 0.01}), "finger_left")


# -- new URDFs from DH / MDH / Hayati files, and `identify convert` ------------------------------
@pytest.mark.parametrize("name, convention", [("puma560", None), ("puma560-dh", None), ("ur5", "hayati"),
                                              ("stanford", None), ("scara", None), ("ur10", None)])
def test_robot_urdf_keeps_fk(tmp_path, name, convention):
    robot = kinident.load_robot(name)
    if convention:
        robot = kinident.convert(robot, convention)
    robot = robot.with_values({p.name: v + 0.01 for p, v in zip(robot.parameters, robot.values)
                               if p.family not in (Family.GAIN,) and p.name in robot.parameter_names})
    path = tmp_path / f"{name}.urdf"
    path.write_text(robot_urdf(robot))
    Q = random_q(robot)
    base = robot.urdf_names.get("base")  # the base frame's link (the URDF's root unless a root turns it)
    np.testing.assert_allclose(urdf_fk(path, Q, "tool0", base), fk(robot, Q), rtol=0, atol=FK_ATOL)
    back = load_urdf(path, "tool0", base)
    assert [j.limits for j in back.joints] == [j.limits if j.limits is not None or j.type == "P" else None
                                              for j in back.joints]
    np.testing.assert_allclose(fk(back, Q), fk(robot, Q), rtol=0, atol=FK_ATOL)


def test_robot_urdf_rejects_closed_loops():
    with pytest.raises(InputError, match="closed loop"):
        robot_urdf(kinident.load_robot("fourbar"))


@pytest.mark.parametrize("source, extra, to", [(UR5, ["--tip", "marker"], "mdh"), (UR5, ["--tip", "marker"], "hayati"),
                                               (ARM, ["--tip", "tool0"], "dh"),
                                               (ARM, ["--tip", "finger_left"], "hayati")])
def test_convert_urdf_to_rows(tmp_path, capsys, source, extra, to):
    out = tmp_path / "robot.yaml"
    assert main(["convert", source, *extra, "--to", to, "--output", str(out)]) == 0
    assert capsys.readouterr().err == ""
    rows = kinident.load_robot(str(out))
    assert rows.convention == to
    tip = extra[1]
    Q = random_q(rows)
    np.testing.assert_allclose(fk(rows, Q), urdf_fk(source, Q, tip), rtol=0, atol=FK_ATOL)


def test_convert_yaml_to_urdf_and_back(tmp_path, capsys):
    out = tmp_path / "ur5.urdf"
    assert main(["convert", "ur5", "--to", "urdf", "--output", str(out)]) == 0
    robot = kinident.load_robot("ur5")
    Q = random_q(robot)
    # ur_description's frames: the REP-103 base_link is UR's base frame (base_link_inertia) turned
    # by 180° about z, so the FK from the root is Rz(π)·fk and from base_link_inertia fk itself.
    turn = np.diag([-1.0, -1.0, 1.0, 1.0])
    np.testing.assert_allclose(urdf_fk(out, Q, "tool0"), turn @ fk(robot, Q), rtol=0, atol=FK_ATOL)
    np.testing.assert_allclose(urdf_fk(out, Q, "tool0", "base_link_inertia"), fk(robot, Q), rtol=0, atol=FK_ATOL)
    again = tmp_path / "again.yaml"
    assert main(["convert", str(out), "--tip", "tool0", "--root", "base_link_inertia", "--to", "dh",
                 "--output", str(again)]) == 0
    np.testing.assert_allclose(fk(kinident.load_robot(str(again)), Q), fk(robot, Q), rtol=0, atol=FK_ATOL)
    doc = yaml.safe_load(again.read_text())
    assert doc["convention"] == "dh" and len(doc["joints"]) == 6
    assert robot_from_dict(doc).n == 6


def test_convert_warns_about_nearly_parallel_mdh(tmp_path, capsys):
    text = Path(UR5).read_text().replace('<origin xyz="0.0 -0.1197 0.425" rpy="0.0 0.0 0.0"/>',
                                         '<origin xyz="0.0 -0.1197 0.425" rpy="0.001 0.0 0.0"/>')
    path = tmp_path / "tilted.urdf"
    path.write_text(text)
    assert main(["convert", str(path), "--tip", "tool0", "--to", "mdh", "--output", str(tmp_path / "m.yaml")]) == 0
    err = capsys.readouterr().err
    assert "from parallel" in err and "--to hayati" in err
    assert main(["convert", str(path), "--tip", "tool0", "--to", "hayati", "--output", str(tmp_path / "h.yaml")]) == 0
    assert capsys.readouterr().err == ""


def test_convert_bad_input_exits_2_without_output(tmp_path, capsys):
    out = tmp_path / "x.yaml"
    assert main(["convert", UR5, "--to", "mdh", "--output", str(out)]) == 2  # several tips
    assert not out.exists()
    capsys.readouterr()
    out = tmp_path / "x.urdf"  # a URDF is named .urdf (x.yaml is refused: issue 18)
    assert main(["convert", "fourbar", "--to", "urdf", "--output", str(out)]) == 2
    assert "closed loop" in capsys.readouterr().err and not out.exists()


def test_placements_base_frame_in_new_urdf(tmp_path):
    robot = kinident.load_robot("puma560")
    from dataclasses import replace

    robot = replace(robot, base_xyz=(0.1, 0.2, 0.3), base_rpy=(0.1, 0.2, 0.3))
    path = tmp_path / "b.urdf"
    path.write_text(robot_urdf(robot))
    root = _elements(path)
    assert root.find("joint[@name='base_joint']/parent").get("link") == "world"
    Q = random_q(robot)
    np.testing.assert_allclose(urdf_fk(path, Q, "tool0"), fk(robot, Q), rtol=0, atol=FK_ATOL)
    np.testing.assert_allclose(urdf_fk(path, Q, "tool0", "base_link"),
                               np.linalg.inv(frame_matrix(robot.base_xyz, robot.base_rpy)) @ fk(robot, Q), atol=FK_ATOL)
