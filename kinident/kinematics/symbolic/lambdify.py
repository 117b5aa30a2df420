"""Compiling the symbolic Jacobian and FK to numpy functions (sympy.lambdify)."""
from __future__ import annotations

import numpy as np

from ...model import Robot
from .core import joint_symbols, parameter_symbols, symbolic_fk, symbolic_jacobian


def lambdify_jacobian(robot: Robot, names=None, measure: str = "position"):
    """A numpy function ``f(Q, values=None) -> (N·k, p)`` evaluating the all-symbolic Jacobian.

    Q is (N, n) or (n,); `values` the full parameter vector in `robot.all_parameter_names`
    order (default: the nominal values). Rows are pose-major (x, y, z [, rx, ry, rz] per pose)
    and columns follow `names` (default `robot.parameter_names`), as in `kinident.jacobian`.
    """
    J = symbolic_jacobian(robot, names, measure, nominal=False)
    k, ncol = J.shape
    fn = _lambdify(robot, list(J))  # row-major entries

    def f(Q, values=None):
        arr = fn(Q, values)  # (k·p, N)
        N = arr.shape[1]
        return arr.reshape(k, ncol, N).transpose(2, 0, 1).reshape(N * k, ncol)

    f.expression = J
    return f


def lambdify_fk(robot: Robot):
    """A numpy function ``f(Q, values=None) -> (N, 4, 4)`` evaluating `symbolic_fk` with every
    parameter symbolic (`values` in `robot.all_parameter_names` order; default nominal)."""
    import sympy

    R, p = symbolic_fk(robot)
    fn = _lambdify(robot, list(sympy.Matrix.hstack(R, p)))  # row-major 3x4

    def f(Q, values=None):
        arr = fn(Q, values)
        N = arr.shape[1]
        T = np.zeros((N, 4, 4))
        T[:, :3, :] = arr.reshape(3, 4, N).transpose(2, 0, 1)
        T[:, 3, 3] = 1.0
        return T

    f.expression = (R, p)
    return f


def _lambdify(robot: Robot, entries: list):
    """Compile sympy expressions in (q, all parameters) to ``g(Q, values) -> (len(entries), N)``."""
    import sympy

    q, params = joint_symbols(robot), parameter_symbols(robot)
    # The entries are trees with massive sharing (each step reuses the previous frame), so
    # anything that walks them as trees is exponential (~10 s for the PUMA 560 Jacobian): use
    # the DAG-aware cse without its tree-walking optimisations and canonical ordering, and skip
    # lambdify's implemented-function scan. That compiles the PUMA Jacobian in ~0.3 s.
    fn = sympy.lambdify((q, params), entries, modules="numpy", use_imps=False,
                        cse=lambda e: sympy.cse(e, optimizations=None, order="none"))
    n_params = len(params)

    def g(Q, values=None):
        Q = np.asarray(Q, dtype=float)
        if Q.ndim == 1:
            Q = Q[None, :]
        if Q.ndim != 2 or Q.shape[1] != robot.n:
            raise ValueError(f"{robot.name}: expected joint values of shape (N, {robot.n}), got {Q.shape}")
        vals = robot.values if values is None else np.asarray(values, dtype=float)
        if vals.shape != (n_params,):
            raise ValueError(f"{robot.name}: expected {n_params} parameter values, got shape {vals.shape}")
        N = Q.shape[0]
        out = fn(tuple(Q.T), tuple(vals.tolist()))
        if not out:
            return np.empty((0, N))
        return np.stack([np.broadcast_to(np.asarray(e, dtype=float), (N,)) for e in out])

    return g
