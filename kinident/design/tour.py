"""The order the chosen poses are measured in: a short joint-space tour from home.

The robot starts at home (the robot file's first named configuration, else all joints at 0)
and visits every chosen pose once; the tour is an open path (it need not come back). A move's
cost is the time of a synchronous point-to-point move, max_j |Δq_j| / v_j, where every sensed
joint has a velocity limit v_j (a URDF's <limit velocity>, a robot file's `velocity:`): seconds.
Without them it is max_j w_j·|Δq_j| with w_j = 1 for a revolute joint (radians) and 1/L for a
prismatic one (L the robot's reach: a slide of L moves the tip as far as a turn of 1 rad at
reach L), in rad. The max, not a sum, because the joints move together and the slowest decides.

The tour is the nearest-neighbour path from home, then 2-opt moves (reverse a stretch of the
path) while one shortens it by more than IMPROVE of its length, the best move for each stretch
start taken (vectorised over the stretch ends). The same 2-opt also runs from the poses' own
order, and the shorter of the two paths is kept (the first on a tie), so the tour is never
longer than the order the poses came in. The order never changes which poses are chosen, only
the sequence; ties go to the lower index, so the same set gives the same tour.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

IMPROVE = 1e-12  # relative: a 2-opt move must shorten the path by more than this (no cycling on rounding)
MAX_PASSES = 1000  # 2-opt passes over all stretch starts; each strictly shortens the path, so this is a guard


@dataclass(frozen=True)
class JointMetric:
    weights: np.ndarray  # (n,) per model joint: 1/v_j, or 1 (R) and 1/L (P); 0 for passive joints
    unit: str  # "s" or "rad"
    how: str  # one line: what the cost of a move is

    def cost(self, a: np.ndarray, B: np.ndarray) -> np.ndarray:
        """(m,) the cost of the moves from pose a (n,), or from each pose of a (m, n), to each
        pose of B (m, n)."""
        return np.max(np.abs(B - a) * self.weights, axis=1)


def joint_metric(model) -> JointMetric:
    """The metric of a model's sensed joints (see the module docstring)."""
    sensed = [i for i, j in enumerate(model.joints) if not j.passive]
    w = np.zeros(model.n)
    speeds = [model.joints[i].velocity for i in sensed]
    if all(v is not None and v > 0 for v in speeds):
        w[sensed] = [1.0 / v for v in speeds]
        return JointMetric(w, "s", "max over joints of |Δq|/v, v the joints' velocity limits")
    for i in sensed:
        w[i] = 1.0 if model.joints[i].type == "R" else 1.0 / model.reach
    how = "max over joints of |Δq| (rad; a prismatic joint's m divided by the reach L), no velocity limits given"
    return JointMetric(w, "rad", how)


def home_of(robot, n: int) -> tuple[np.ndarray, str]:
    """(home (n,) for a model of n joints, its name): the robot's first named configuration,
    else zeros; joints the model adds (a door's hinge) at 0."""
    home = np.zeros(n)
    if robot.configurations:
        name, q = next(iter(robot.configurations.items()))
        k = min(n, len(q))
        home[:k] = np.asarray(q, dtype=float)[:k]
        return home, str(name)
    return home, "zeros"


def path_length(Q: np.ndarray, order, home: np.ndarray, metric: JointMetric) -> float:
    """The cost of visiting Q[order] from home."""
    P = np.vstack([home[None, :], Q[np.asarray(order, dtype=int)]])
    return float(np.sum(metric.cost(P[:-1], P[1:])))


def tour(Q: np.ndarray, home: np.ndarray, metric: JointMetric) -> np.ndarray:
    """A permutation of range(len(Q)): a short path from home through every pose, no longer
    than range(len(Q)) itself."""
    m = Q.shape[0]
    if m <= 1:
        return np.arange(m)
    paths = [_two_opt(Q, home, nearest_neighbour(Q, home, metric), metric),
             _two_opt(Q, home, np.arange(m), metric)]
    lengths = [path_length(Q, p, home, metric) for p in paths]
    return paths[int(np.argmin(lengths))]


def nearest_neighbour(Q: np.ndarray, home: np.ndarray, metric: JointMetric) -> np.ndarray:
    """The path that always moves to the nearest pose not yet visited, from home."""
    m = Q.shape[0]
    order = np.empty(m, dtype=int)
    left = np.ones(m, dtype=bool)
    at = home
    for k in range(m):  # m is the chosen poses (tens), not the candidates
        cand = np.flatnonzero(left)
        nxt = int(cand[np.argmin(metric.cost(at, Q[cand]))])
        order[k], left[nxt], at = nxt, False, Q[nxt]
    return order


def _two_opt(Q, home, order, metric) -> np.ndarray:
    """2-opt on the open path home, Q[order[0]], ..., Q[order[-1]]: reversing order[i..j]
    replaces the moves (i−1 → i) and (j → j+1) by (i−1 → j) and (i → j+1); past the end there
    is no move. For each i the best j is found at once."""
    m = len(order)
    for _ in range(MAX_PASSES):
        improved = False
        for i in range(m - 1):
            P = Q[order]
            prev = home if i == 0 else P[i - 1]
            j = np.arange(i + 1, m)
            old_in = metric.cost(prev, P[i:i + 1])[0]
            nxt = np.vstack([P[i + 2:], np.zeros((1, Q.shape[1]))])  # the pose after j (none after the last)
            last = j == m - 1
            old_out = np.where(last, 0.0, metric.cost(P[j], nxt))
            new_in = metric.cost(prev, P[j])
            new_out = np.where(last, 0.0, metric.cost(P[i], nxt))
            gain = (old_in + old_out) - (new_in + new_out)
            k = int(np.argmax(gain))
            total = path_length(Q, order, home, metric)
            if gain[k] > IMPROVE * max(total, 1e-300):
                order[i:j[k] + 1] = order[i:j[k] + 1][::-1].copy()
                improved = True
        if not improved:
            break
    return order


def measuring_order(exp, order: str) -> tuple[np.ndarray, dict]:
    """(the permutation of the experiment's poses to measure them in, what the tour reports):
    the tour from home with order="tour", the poses' own order with "selection"; the path
    lengths of both orders are reported either way."""
    home, home_name = home_of(exp.robot, exp.model.n)
    metric = joint_metric(exp.model)
    own = np.arange(exp.n_poses)
    perm = tour(exp.Q, home, metric) if order == "tour" else own
    return perm, {"metric": metric.how, "unit": metric.unit, "home": home_name,
                  "length": path_length(exp.Q, perm, home, metric),
                  "length_selection_order": path_length(exp.Q, own, home, metric)}


__all__ = ["IMPROVE", "JointMetric", "home_of", "joint_metric", "measuring_order", "nearest_neighbour", "path_length",
           "tour"]
