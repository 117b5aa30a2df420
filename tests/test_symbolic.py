"""The symbolic (sympy) kinematics and Jacobian against the numeric ones, and the report."""
from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinident
from kinident import Family
from kinident.kinematics import symbolic as S
from kinident.model import convert
from kinident.report.symbolic import symbolic_report

sympy = pytest.importorskip("sympy")

ROOT = Path(__file__).resolve().parents[1]
MEASURES = ("position", "pose")


def _families_robot() -> kinident.Robot:
    """PUMA 560 with a full tool frame (rpy), an offset base, and gains/base/tool switched on."""
    base = kinident.load_robot("puma560")
    r = dataclasses.replace(base, name="puma560+families", base_xyz=(0.1, -0.2, 0.3),
                            base_rpy=(0.05, -0.1, 0.2), tool_xyz=(0.02, -0.03, 0.12),
                            tool_rpy=(0.3, -0.2, 0.5))
    return r.with_families(Family.GAIN, Family.BASE, Family.TOOL)


def _calibrated_scara() -> kinident.Robot:
    """A "calibrated" robot: every geometric parameter off its round value by ~1e-3, so no angle
    is a multiple of π/12 and the nominal walk takes the float_trig path."""
    base = kinident.load_robot("scara")
    rng = np.random.default_rng(5)
    return base.with_values({nm: base.nominal()[nm] + 1e-3 * rng.normal() for nm in base.parameter_names})


def _hayati() -> kinident.Robot:
    """A Hayati-convention arm (Rx(α)·Ry(β)·Tx(a)·Rz(θ) rows) with nearly parallel axes 2, 3."""
    J = kinident.Joint
    return kinident.Robot("hayati3", "hayati",
                          (J("R", a=0.0, alpha=0.0, beta=0.0), J("R", a=0.5, alpha=math.pi / 2, beta=0.01),
                           J("R", a=0.4, alpha=0.0, beta=-0.02, theta=0.1)), tool_xyz=(0.3, 0.0, 0.1))


ROBOTS = {
    "puma560": lambda: kinident.load_robot("puma560"),  # mdh
    "puma560-dh": lambda: kinident.load_robot("puma560-dh"),  # dh
    "stanford": lambda: kinident.load_robot("stanford"),  # dh with a prismatic joint
    "families": _families_robot,  # gains, base, tool (with rpy) switched on
    "calibrated-scara": _calibrated_scara,  # mdh with a prismatic joint, no round angles
    "hayati": _hayati,
}


@lru_cache(maxsize=None)
def robot(key: str) -> kinident.Robot:
    return ROBOTS[key]()


@lru_cache(maxsize=None)
def jac_fn(key: str, measure: str):
    return S.lambdify_jacobian(robot(key), measure=measure)


@lru_cache(maxsize=None)
def fk_fn(key: str):
    return S.lambdify_fk(robot(key))


def _poses(r: kinident.Robot, seed: int, N: int = 5) -> np.ndarray:
    lim = r.limits
    return np.random.default_rng(seed).uniform(lim[:, 0], lim[:, 1], size=(N, r.n))


def _perturbed(r: kinident.Robot, seed: int) -> np.ndarray:
    """Nominal values plus a random perturbation (gains away from 1 too), to exercise every
    symbol rather than only the nominal point."""
    rng = np.random.default_rng(seed + 1000)
    return r.values + rng.normal(0.0, 0.05, r.values.size)


def _close(A, B, rel=1e-10):
    A, B = np.asarray(A), np.asarray(B)
    assert A.shape == B.shape
    scale = max(1.0, float(np.abs(B).max()))
    assert float(np.abs(A - B).max()) <= rel * scale


# -- Jacobian --------------------------------------------------------------------------------
@pytest.mark.parametrize("measure", MEASURES)
@pytest.mark.parametrize("key", list(ROBOTS))
@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), perturb=st.booleans())
def test_lambdified_jacobian_matches_numeric(key, measure, seed, perturb):
    r = robot(key)
    Q = _poses(r, seed)
    values = _perturbed(r, seed) if perturb else None
    got = jac_fn(key, measure)(Q, values)
    want = kinident.jacobian(r, Q, measure, values=values)
    _close(got, want)


@pytest.mark.parametrize("key", list(ROBOTS))
def test_jacobian_layout(key):
    r = robot(key)
    for measure, k in (("position", 3), ("pose", 6)):
        J = S.symbolic_jacobian(r, measure=measure)
        assert J.shape == (k, len(r.parameter_names))
        assert jac_fn(key, measure)(_poses(r, 0, N=4)).shape == (4 * k, len(r.parameter_names))
    # one pose given as a vector, and an explicit subset of columns
    names = r.parameter_names[::3]
    f = S.lambdify_jacobian(r, names=names)
    q = _poses(r, 1, N=1)[0]
    _close(f(q), kinident.jacobian(r, q, names=names))


@pytest.mark.parametrize("simplify", [None, False])  # None: the default (simplified) path
@pytest.mark.parametrize("key", list(ROBOTS))
def test_nominal_jacobian_matches_numeric(key, simplify):
    """nominal=True substitutes the nominal values (exactly where they are round): still the
    same Jacobian, whether simplified (local cross products, base rotation applied last,
    `tidy`) or not (the plain world-frame walk)."""
    r = robot(key)
    q = S.joint_symbols(r)
    for measure in MEASURES:
        J = S.symbolic_jacobian(r, measure=measure, nominal=True, simplify=simplify)
        assert J.free_symbols <= set(q)
        f = sympy.lambdify([q], list(J), "numpy")
        for qv in _poses(r, 7, N=3):
            got = np.array([float(v) for v in f(qv)]).reshape(J.shape)
            _close(got, kinident.jacobian(r, qv, measure))


@pytest.mark.parametrize("key", list(ROBOTS))
def test_nominal_fk_matches_numeric(key):
    r = robot(key)
    q = S.joint_symbols(r)
    for simplify in (None, False):
        R, p = S.symbolic_fk(r, nominal=True, simplify=simplify)
        assert (R.free_symbols | p.free_symbols) <= set(q)
        f = sympy.lambdify([q], list(R.row_join(p)), "numpy")
        for qv in _poses(r, 11, N=3):
            got = np.array([float(v) for v in f(qv)]).reshape(3, 4)
            _close(got, kinident.fk(r, qv)[0][:3, :])


def test_nominal_keep_leaves_those_symbolic():
    r = robot("puma560")
    J = S.symbolic_jacobian(r, names=["a2"], nominal=True, keep=["alpha1"])
    assert sympy.Symbol("alpha1", real=True) in J.free_symbols
    with pytest.raises(ValueError):
        S.symbolic_jacobian(r, nominal=True, keep=["nope"])
    with pytest.raises(ValueError):
        S.symbolic_jacobian(r, names=["nope"])
    with pytest.raises(ValueError):
        S.symbolic_jacobian(r, measure="orientation")


# -- forward kinematics ----------------------------------------------------------------------
@pytest.mark.parametrize("key", list(ROBOTS))
@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), perturb=st.booleans())
def test_symbolic_fk_matches_numeric(key, seed, perturb):
    r = robot(key)
    Q = _poses(r, seed)
    values = _perturbed(r, seed) if perturb else None
    _close(fk_fn(key)(Q, values), kinident.fk(r, Q, values))


def test_symbolic_fk_shapes_and_symbols():
    r = robot("puma560")
    R, p = S.symbolic_fk(r)
    assert R.shape == (3, 3) and p.shape == (3, 1)
    names = {s.name for s in R.free_symbols | p.free_symbols}
    assert {"q1", "q6", "alpha0", "theta1", "a2", "d3"} <= names
    # nominal: only joint variables; evaluated exactly at q = 0
    Rn, pn = S.symbolic_fk(r, nominal=True)
    q = S.joint_symbols(r)
    assert (Rn.free_symbols | pn.free_symbols) <= set(q)
    T = kinident.fk(r, np.zeros(r.n))[0]
    at0 = {s: 0 for s in q}
    _close(np.array(Rn.xreplace(at0), dtype=float), T[:3, :3])
    _close(np.array(pn.xreplace(at0), dtype=float).ravel(), T[:3, 3])


def test_exact_values():
    assert S.exact_value(0.4318, angle=False) == sympy.Rational(2159, 5000)
    assert S.exact_value(-math.pi / 2, angle=True) == -sympy.pi / 2
    assert S.exact_value(math.radians(15), angle=True) == sympy.pi / 12
    assert S.exact_value(0.0, angle=True) == 0
    assert S.exact_value(0.1, angle=True) == sympy.Rational(1, 10)  # not a multiple of π/12


def test_latex_names():
    # latex_names(robot): symbol -> LaTeX, from the parameter records (and q_{i} for joints)
    puma = kinident.load_robot("puma560").with_families(Family.GAIN, Family.BASE)
    hay = convert(kinident.load_robot("ur5"), "hayati")  # has beta2
    ln = {s.name: tex for s, tex in S.latex_names(puma).items()}
    ln.update({s.name: tex for s, tex in S.latex_names(hay).items() if s.name == "beta2"})
    assert ln["alpha2"] == r"\alpha_{2}"
    assert ln["a2"] == "a_{2}"
    assert ln["d3"] == "d_{3}"
    assert ln["theta1"] == r"\theta_{1}"
    assert ln["beta2"] == r"\beta_{2}"
    assert ln["k1"] == "k_{1}"
    assert ln["base_x"] == r"\mathrm{base}_{x}"
    assert ln["q1"] == "q_{1}" and ln["q6"] == "q_{6}"
    # one entry per parameter and joint variable, keyed by the symbols the Jacobian uses
    assert set(S.latex_names(puma)) == set(S.parameter_symbols(puma)) | set(S.joint_symbols(puma))
    # and the records agree with the dict
    assert all(ln[p.name] == p.latex for p in puma.parameters)
    # sympy's own printer agrees for the joint-row names
    for nm in ("alpha2", "a2", "theta1", "beta2", "k1"):
        assert sympy.latex(sympy.Symbol(nm)) == ln[nm]


# -- the notes' planar example ---------------------------------------------------------------
def test_planar3r_hand_derivation():
    # Hand derivation (design notes, section 5): the planar arm's tool point is
    #     x = l1 cos q1 + l2 cos(q1 + q2) + l3 cos(q1 + q2 + q3)
    #     y = l1 sin q1 + l2 sin(q1 + q2) + l3 sin(q1 + q2 + q3)
    # and in the MDH table l1 = a1, l2 = a2 (a_{i-1} on rows 2, 3), l3 = tool_x. So
    #     ∂x/∂a1 = cos q1,   ∂x/∂a2 = cos(q1 + q2)
    # (and ∂y/∂a1 = sin q1, ∂y/∂a2 = sin(q1 + q2)).
    r = kinident.load_robot("planar3r")
    q1, q2, q3 = S.joint_symbols(r)
    names = r.parameter_names
    expect = {"a1": (sympy.cos(q1), sympy.sin(q1)), "a2": (sympy.cos(q1 + q2), sympy.sin(q1 + q2))}
    J = S.symbolic_jacobian(r, nominal=True)
    # fully symbolic, then the nominal values put in by hand (theta = alpha = 0, ...)
    Jfull = S.symbolic_jacobian(r)
    subs = dict(zip(S.parameter_symbols(r), (S.exact_value(v, False) for v in r.values)))
    for nm, (ex, ey) in expect.items():
        c = names.index(nm)
        assert sympy.simplify(J[0, c] - ex) == 0
        assert sympy.simplify(J[1, c] - ey) == 0
        assert J[0, c] == ex  # the report's cheap simplification already gets there
        assert sympy.simplify(Jfull[0, c].xreplace(subs) - ex) == 0
    # and the tool point itself is the hand formula
    _, p = S.symbolic_fk(r, nominal=True)
    x = 1 * sympy.cos(q1) + sympy.Rational(4, 5) * sympy.cos(q1 + q2) + sympy.Rational(1, 2) * sympy.cos(q1 + q2 + q3)
    assert sympy.simplify(p[0] - x) == 0


# -- the report ------------------------------------------------------------------------------
def test_report_puma560_md():
    r = kinident.load_robot("puma560")
    text = symbolic_report(r)
    assert text.startswith("# Symbolic position Jacobian: puma560")
    assert "substituted" in text.splitlines()[2]
    ln = {s.name: tex for s, tex in S.latex_names(r).items()}
    for nm in r.parameter_names:
        assert f"## {r.parameter(nm).symbol}\n" in text
        assert f"\\frac{{\\partial p}}{{\\partial {ln[nm]}}}" in text
    for s in ("A0", "D1", "α0", "θ1", "θ6"):
        assert s in text
    # the headings are the notes' table names, in table order (independent of the records)
    notes = [f"{s}{i}" for s, rows in (("A", range(6)), ("D", range(1, 7)), ("α", range(6)), ("θ", range(1, 7)))
             for i in rows]
    assert [line[3:] for line in text.splitlines() if line.startswith("## ")] == notes
    assert r"\frac{\partial p}{\partial a_{2}} = \begin{bmatrix}" in text
    assert text.count("$$") == 2 * len(r.parameter_names)


def test_report_text_and_errors():
    r = kinident.load_robot("planar3r")
    text = symbolic_report(r, fmt="text")
    assert "A1 (a1):\n  x: cos(q1)\n  y: sin(q1)\n  z: 0" in text
    assert "A2 (a2):\n  x: cos(q1 + q2)" in text
    assert "$$" not in text
    with pytest.raises(ValueError):
        symbolic_report(r, fmt="html")


def test_report_families_robot():
    r = robot("families")
    text = symbolic_report(r, fmt="md")
    assert "## tool_roll" in text and r"\mathrm{tool}_{\mathrm{roll}}" in text and "## K1" in text
    assert "shown to 6 significant digits" in text  # its base/tool angles are not multiples of 15°


def test_report_hayati_floats_are_rounded():
    text = symbolic_report(robot("hayati"), fmt="text")
    assert "β1 (beta1):" in text
    assert "0.999950000416665" not in text and "0.99995*cos(q1)" in text  # cos(0.01), 6 digits


def test_import_does_not_load_sympy():
    code = ("import sys, kinident; before = 'sympy' in sys.modules; import kinident.kinematics.symbolic; "
            "print(before, 'sympy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    before, after = out.stdout.split()
    assert after == before == "False"
