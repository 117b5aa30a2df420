"""Symbolic kinematics and identification Jacobian (sympy), built the same way as the numeric ones.

The chain's elementary transforms (`robot.steps`) are walked with sympy expressions instead of
arrays: the frame is carried as its three axis columns and its origin, and every step records
its world axis and the origin of the frame it acts in. The Jacobian column of a parameter is
then, exactly as in `kinident.jacobian`,

* rotation step about world axis w through o:  ∂p/∂θ = w × (p − o),  ∂r/∂θ = w;
* translation step along w:                    ∂p/∂d = w,            ∂r/∂d = 0;
* joint gain k (amount = offset + k·q):        the offset's column times q.

Nothing is differentiated, so the expressions stay as small as the chain itself (differentiating
the PUMA 560 tip position with all 24+ parameters symbolic and then simplifying takes minutes).

Symbols: joint variables ``q1 … qn``; parameters named as in `robot.all_parameter_names`
(``a2``, ``alpha2``, ``theta3``, ``k1``, ``base_x``, …), all declared real. Sympy prints
``alpha2`` as ``\\alpha_{2}`` and ``a2`` as ``a_{2}`` by itself; `latex_names` takes each
parameter's LaTeX from its record (upright names for the base/tool parameters).

With ``nominal=True`` the robot's nominal values are substituted *exactly* (`exact_value`:
lengths via ``nsimplify(rational=True)``, so 0.4318 is 2159/5000; angles that are multiples of
π/12 become exact multiples of π, so cos(−π/2) is 0 and whole terms drop out), leaving only q
symbolic. Steps whose amount is exactly zero are skipped (as the numeric walk does), which is
what keeps nominal expressions short. Other constant angles (a calibrated α = −89.98°) get
15-digit float sines and cosines (`float_trig`): kept exact they multiply out without end.

Simplification is cheap by design, and only on by default in nominal mode (`tidy`: expand,
sin² → 1 − cos², collect angle sums with sympy's TR10i rule, applied to every frame entry as
the walk goes, so sums build up one joint at a time). Two more things keep it fast: the
Jacobian's cross products are taken in each step's own frame, R_k·(e × v_k) with v_k the tip
seen from that frame, built backwards (the same vector as w × (p − o), but with nothing to
cancel), and a constant leading transform (base, Rx(α0)·Tx(a0)) is applied once at the end.
trigsimp gives no shorter results 10-80x slower (PUMA 560: 3 s, UR5: 20 s) and simplify()
takes minutes. With parameters symbolic the entries are left as the walk builds them (products
of sines and cosines, unexpanded, sharing sub-trees); `lambdify_jacobian` compiles them with a
DAG-aware common-subexpression elimination.

Nominal PUMA 560 or UR5 columns take a fraction of a second (0.4-0.5 s, ~400-700 operations); a
"calibrated" 6-axis arm (every angle and length off its round value, so nothing drops out) takes
~40 s and ~300x the size. `benchmarks/bench_symbolic.py` measures both.

sympy is imported inside the functions only: importing this module is cheap (the CLI imports it
lazily, and must start fast).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

from ...model import Robot, Unit

_PAIRS = {0: (1, 2), 1: (2, 0), 2: (0, 1)}  # rotation about k turns column u towards column v
_MEASURE_ROWS = {"position": 3, "pose": 6}
_CHOP = 1e-13  # float coefficients below this are rounding residue (see `tidy`)
_TR10I_TERMS = 24  # sums longer than this are left expanded by `tidy` (PUMA 560, UR5: at most 8)


# -- symbols and exact values ---------------------------------------------------------------
def joint_symbols(robot: Robot) -> tuple:
    """The joint variables q1 … qn (real sympy symbols)."""
    import sympy

    return tuple(sympy.Symbol(f"q{i}", real=True) for i in range(1, robot.n + 1))


def parameter_symbols(robot: Robot) -> tuple:
    """One real sympy symbol per entry of `robot.all_parameter_names`, named after it."""
    import sympy

    return tuple(sympy.Symbol(nm, real=True) for nm in robot.all_parameter_names)


def latex_names(robot: Robot) -> dict:
    """sympy symbol -> LaTeX, from the parameter records (alpha2 -> \\alpha_{2}, base_x ->
    \\mathrm{base}_{x}) and q_{i} for the joint variables."""
    out = {s: p.latex for s, p in zip(parameter_symbols(robot), robot.parameters)}
    out.update({s: f"q_{{{i}}}" for i, s in enumerate(joint_symbols(robot), start=1)})
    return out


def exact_value(value: float, angle: bool):
    """An exact sympy number for a nominal value: k·π/12 for angles that are such a multiple
    (to 1e-12), otherwise the rational of the float's shortest decimal form (0.4318 -> 2159/5000)."""
    import sympy

    value = float(value)
    if angle:
        m = value / (math.pi / 12)
        if abs(m - round(m)) < 1e-12 * max(1.0, abs(m)):
            return sympy.Rational(int(round(m)), 12) * sympy.pi
    return sympy.nsimplify(value, rational=True)


def is_angle(robot: Robot, name: str) -> bool:
    return robot.parameter(name).unit is Unit.ANGLE


def _parameter_vector(robot: Robot, nominal: bool, keep=()) -> list:
    """Per `all_parameter_names`: its symbol, or (nominal and not kept) its exact nominal value."""
    syms = parameter_symbols(robot)
    if not nominal:
        return list(syms)
    keep = set(keep)
    unknown = keep - set(robot.all_parameter_names)
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)}")
    return [sym if nm in keep else exact_value(v, is_angle(robot, nm))
            for nm, v, sym in zip(robot.all_parameter_names, robot.values, syms)]


# -- the symbolic walk ---------------------------------------------------------------------
@dataclass
class SymbolicWalk:
    """Tip frame (axis columns, origin) and, per step, the world axis and origin before it."""

    axes: list  # three sympy 3x1 matrices
    origin: object  # sympy 3x1
    step_axis: list  # per step: world direction of its axis (3x1)
    step_origin: list  # per step: world origin of the frame it acts in (3x1)
    step_frame: list  # per step: the three world axis columns of that frame
    step_trig: list  # per step: (cos, sin) of its angle, the translation amount, or None (zero)
    q: tuple  # joint symbols
    params: list  # per all_parameter_names: symbol or exact value


def symbolic_walk(robot: Robot, nominal: bool = False, keep=(), simplify: bool = False,
                  float_trig: bool = True) -> SymbolicWalk:
    """Walk `robot.steps` symbolically (see the module docstring for `nominal` and `keep`).

    `simplify` tidies every frame entry as soon as it is made (`tidy`), so that angle sums are
    collected one joint at a time (cos(q1 + q2), then cos(q1 + q2 + q3), ...). That is cheap when
    only q is symbolic; with symbolic parameters the expansion it needs grows quickly.

    `float_trig` (nominal values only): the sine and cosine of a constant angle that is not an
    exact multiple of π/12 (say a calibrated α = −89.98°) are evaluated to 15-digit floats. Kept
    exact, every such rotation doubles the number of terms (cos(1/20)·sin(1/10)·... cannot
    merge), and a calibrated 6-axis arm takes minutes; as floats the coefficients merge.
    """
    q = joint_symbols(robot)
    vals = _parameter_vector(robot, nominal, keep)
    return _walk(robot, vals, q, 0, len(robot.steps), simplify, float_trig)


def _walk(robot: Robot, vals, q, start: int, stop: int, simplify: bool, float_trig: bool) -> SymbolicWalk:
    """Walk steps[start:stop] from the identity frame; per-step lists are indexed like
    `robot.steps` (None outside the range)."""
    import sympy

    cols = [sympy.Matrix([1, 0, 0]), sympy.Matrix([0, 1, 0]), sympy.Matrix([0, 0, 1])]
    origin = sympy.zeros(3, 1)
    none = [None] * len(robot.steps)
    s_axis, s_origin, s_frame, s_trig = list(none), list(none), list(none), list(none)
    fix = (lambda m: m.applyfunc(tidy)) if simplify else (lambda m: m)
    for k in range(start, stop):
        s = robot.steps[k]
        amount = exact_value(s.const, s.kind == "R") if s.param < 0 else vals[s.param]  # constant step
        if s.joint >= 0:
            amount = amount + (q[s.joint] if s.gain < 0 else vals[s.gain] * q[s.joint])
        s_axis[k], s_origin[k], s_frame[k] = cols[s.axis], origin, cols
        if amount == 0:
            continue  # identity step (recorded above: its column still exists)
        if s.kind == "P":
            s_trig[k] = amount
            origin = fix(origin + amount * cols[s.axis])
        else:
            u, v = _PAIRS[s.axis]
            c, sn = _cos_sin(amount, float_trig)
            s_trig[k] = (c, sn)
            cu, cv = cols[u], cols[v]
            cols = list(cols)
            cols[u] = fix(c * cu + sn * cv)
            cols[v] = fix(c * cv - sn * cu)
    return SymbolicWalk(cols, origin, s_axis, s_origin, s_frame, s_trig, q, vals)


def _split_walk(robot: Robot, nominal: bool, keep, float_trig: bool):
    """For simplifying: the constant leading steps (base, and e.g. Rx(α0)·Tx(a0)) walked on their
    own, giving (R0, t0), and the rest walked from the identity frame. Everything downstream is
    then R0·(local): a non-trivial base rotation is applied once, at the end, instead of
    multiplying into every frame of the chain (which made the walk ~5x slower)."""
    import sympy

    q = joint_symbols(robot)
    vals = _parameter_vector(robot, nominal, keep)
    m = next((k for k, s in enumerate(robot.steps) if s.joint >= 0), len(robot.steps))
    pre = _walk(robot, vals, q, 0, m, True, float_trig)
    rest = _walk(robot, vals, q, m, len(robot.steps), True, float_trig)
    return m, sympy.Matrix.hstack(*pre.axes), pre.origin, pre, rest


def _rotate(R0, v):
    """R0·v for a constant rotation R0, expanded (coefficients merge) but not re-collected: the
    angle sums were collected in `v`, and TR10i over the ~3x longer rotated sums costs ~10x."""
    if all(x in (0, 1, -1) for x in R0):  # a signed permutation (the usual case: no base rotation)
        return R0 * v
    return (R0 * v).applyfunc(lambda e: tidy(e, collect=False))


def _cos_sin(amount, float_trig: bool):
    import sympy

    c, sn = sympy.cos(amount), sympy.sin(amount)
    if float_trig and amount.is_number and (c.has(sympy.cos, sympy.sin) or sn.has(sympy.cos, sympy.sin)):
        c, sn = sympy.Float(math.cos(float(amount)), 15), sympy.Float(math.sin(float(amount)), 15)
    return c, sn


def _tip_in_step_frames(robot: Robot, w: SymbolicWalk, simplify: bool, down_to: int = 0) -> list:
    """Per step k >= `down_to`: the tip's coordinates in the frame step k acts in,
    T_k·T_{k+1}···0, built backwards from the tip (so it holds only the joint variables from
    step k on). Entries below `down_to` are None."""
    import sympy

    fix = (lambda m: m.applyfunc(tidy)) if simplify else (lambda m: m)
    v = sympy.zeros(3, 1)
    out = [None] * len(robot.steps)
    for k in range(len(robot.steps) - 1, down_to - 1, -1):
        s, trig = robot.steps[k], w.step_trig[k]
        if trig is not None:
            v = list(v)
            if s.kind == "P":
                v[s.axis] = v[s.axis] + trig
            else:  # new-frame coordinates (.., v_u, v_v) -> old: rotate by the step's angle
                (c, sn), (a, b) = trig, _PAIRS[s.axis]
                v[a], v[b] = c * v[a] - sn * v[b], sn * v[a] + c * v[b]
            v = fix(sympy.Matrix(v))
        out[k] = v
    return out


def tidy(expr, collect: bool = True):
    """A cheap trigonometric normal form: expand; replace sin(x)**2 by 1 − cos(x)**2 (so
    sin² + cos² cancels: the exact normal form for these identities); expand again; collect
    cos(a)cos(b) − sin(a)sin(b) into cos(a + b) etc. (sympy's fu rule TR10i).

    Applied entry by entry during the walk and once more on the Jacobian columns. On the nominal
    PUMA 560 (24 columns) that takes ~0.2 s and gives expressions no longer than
    ``trigsimp(expand(.))`` does in ~3 s (UR5: ~0.3 s against ~20 s); trigsimp alone also leaves
    product-to-sum terms like sin(q1 − q3), and simplify() takes minutes. Sums of more than
    `_TR10I_TERMS` terms are left expanded (TR10i tries every pair of terms).
    """
    import sympy
    from sympy.simplify.fu import TR10i

    if not expr.has(sympy.sin, sympy.cos):
        return expr if expr.is_number else sympy.expand(expr)
    e = sympy.expand(expr)
    e = e.replace(lambda x: x.is_Pow and isinstance(x.base, sympy.sin) and x.exp.is_Integer and x.exp >= 2,
                  lambda x: (1 - sympy.cos(x.base.args[0]) ** 2) ** (x.exp // 2) * sympy.sin(x.base.args[0]) ** (x.exp % 2))
    e = sympy.expand(e)
    if e.has(sympy.Float):  # float_trig coefficients: drop rounding residue (sin² + cos² − 1 ~ 1e-17)
        e = e.xreplace({f: sympy.S.Zero for f in e.atoms(sympy.Float) if abs(f) < _CHOP})
    if not collect or (e.is_Add and len(e.args) > _TR10I_TERMS):
        return e
    return TR10i(e)


def symbolic_fk(robot: Robot, nominal: bool = False, keep=(), simplify: bool | None = None,
                float_trig: bool = True):
    """Base-to-tool transform as (R 3x3, p 3x1) sympy matrices, in q1..qn and (unless `nominal`)
    the parameters named after `robot.all_parameter_names`. `simplify` (default: when nominal and
    nothing kept) tidies the entries as the walk goes (`tidy`)."""
    import sympy

    simplify = (nominal and not keep) if simplify is None else simplify
    if not simplify:
        w = symbolic_walk(robot, nominal, keep, False, float_trig)
        return sympy.Matrix.hstack(*w.axes), w.origin
    _, R0, t0, _, rest = _split_walk(robot, nominal, keep, float_trig)
    R = sympy.Matrix.hstack(*(_rotate(R0, c) for c in rest.axes))
    return R, (t0 + _rotate(R0, rest.origin)).applyfunc(tidy)


# -- the symbolic Jacobian -------------------------------------------------------------------
def _columns(robot: Robot, w: SymbolicWalk, names, measure: str, local: bool = False, frame=None):
    """Per name: (position column 3x1, rotation column 3x1), from the recorded walk `w`.

    `local`: take the cross product in the step's own frame, w × (p − o) = R_k (e × v_k) with
    v_k the tip in that frame (`_tip_in_step_frames`): the same vector, but a product of an
    upstream factor (R_k) and a downstream one (v_k) that needs no cancelling, where the world
    form multiplies two long world vectors and relies on sin² + cos² = 1 to shrink back. Used
    when simplifying (several times faster on the nominal PUMA, ~4x on a calibrated one), for
    rotation steps whose frame moves with q (a constant frame, e.g. the base's, gains nothing).

    `frame` = (m, pre, R0, t0): `w` covers steps m.. from the identity frame (`_split_walk`),
    `pre` the constant steps before m; columns are then rotated into the world by R0.
    """
    import sympy

    index = {nm: k for k, nm in enumerate(robot.all_parameter_names)}
    unknown = [nm for nm in names if nm not in index]
    if unknown:
        raise ValueError(f"{robot.name}: unknown parameter(s) {unknown}")
    owner = {s.param: k for k, s in enumerate(robot.steps) if s.param >= 0}
    gain_of = {s.gain: k for k, s in enumerate(robot.steps) if s.gain >= 0}
    m, pre, R0, t0 = frame if frame is not None else (0, None, None, None)
    moving = [local and f is not None and any(c.has(*w.q) for col in f for c in col) for f in w.step_frame]
    wanted = [owner.get(index[nm], gain_of.get(index[nm])) for nm in names]
    wanted = [k for k in wanted if k is not None and moving[k] and robot.steps[k].kind == "R"]
    tips = _tip_in_step_frames(robot, w, True, min(wanted)) if wanted else None
    p_world = None
    fin = _final if local else (lambda e: e)

    out = []
    for nm in names:
        k = index[nm]
        if k in owner:
            st, scale = owner[k], None
        else:  # a gain: the column of the step it multiplies, times q
            st = gain_of[k]
            scale = w.q[robot.steps[st].joint]
        s = robot.steps[st]
        if st < m:  # a constant leading step: world quantities from `pre`
            if p_world is None:
                p_world = t0 + _rotate(R0, w.origin)
            axis = pre.step_axis[st]
            if s.kind == "P":
                col_p, col_r = axis, sympy.zeros(3, 1)
            else:
                col_p, col_r = axis.cross(p_world - pre.step_origin[st]).applyfunc(fin), axis
        else:
            axis = w.step_axis[st]
            if s.kind == "P":
                col_p, col_r = axis, sympy.zeros(3, 1)
            elif moving[st]:
                e = sympy.zeros(3, 1)
                e[s.axis] = 1
                ev = e.cross(tips[st])
                col_p = sum((ev[j] * w.step_frame[st][j] for j in range(3)), sympy.zeros(3, 1))
                col_p, col_r = col_p.applyfunc(fin), axis
            else:
                col_p, col_r = axis.cross(w.origin - w.step_origin[st]).applyfunc(fin), axis
            if R0 is not None:
                col_p, col_r = _rotate(R0, col_p), _rotate(R0, col_r)
        if scale is not None:
            col_p, col_r = col_p * scale, col_r * scale
        out.append((col_p, col_r) if measure == "pose" else (col_p, None))
    return out


def symbolic_jacobian(robot: Robot, names=None, measure: str = "position", nominal: bool = False,
                      keep=(), simplify: bool | None = None, float_trig: bool = True):
    """The identification Jacobian of one pose as a sympy Matrix: 3 rows (x, y, z) for
    "position", 6 (then the world rotation vector) for "pose"; one column per name (default
    `robot.parameter_names`), derivatives with respect to SI values.

    `nominal=True` substitutes the nominal parameter values exactly (except `keep`), leaving q.
    `simplify` (default: only when nominal and nothing kept) tidies the frames during the walk
    and every entry at the end (`tidy`; cheap when only q is symbolic, slow otherwise).
    `float_trig`: see `symbolic_walk` (constant angles that are not multiples of π/12 get float
    sines and cosines).
    """
    import sympy

    if measure not in _MEASURE_ROWS:
        raise ValueError(f"unknown measure {measure!r}; choose from {', '.join(_MEASURE_ROWS)}")
    names = robot.parameter_names if names is None else tuple(names)
    simplify = (nominal and not keep) if simplify is None else simplify
    if simplify:
        m, R0, t0, pre, rest = _split_walk(robot, nominal, keep, float_trig)
        cols = _columns(robot, rest, names, measure, local=True, frame=(m, pre, R0, t0))
    else:
        cols = _columns(robot, symbolic_walk(robot, nominal, keep, False, float_trig), names, measure)
    blocks = [cp if cr is None else cp.col_join(cr) for cp, cr in cols]
    return sympy.Matrix.hstack(*blocks) if blocks else sympy.zeros(_MEASURE_ROWS[measure], 0)


@lru_cache(maxsize=4096)  # sympy expressions are immutable and hashable; columns repeat a lot
def _final(expr):
    """`tidy`, then the shorter of that and its common factors pulled out (factor_terms)."""
    import sympy

    e = tidy(expr)
    f = sympy.factor_terms(e)
    return f if sympy.count_ops(f) < sympy.count_ops(e) else e
