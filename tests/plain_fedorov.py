"""The plain pose-selection algorithm, written independently of kinident.design, as the
baseline the tool's selection must never lose to (tests/test_select_exchange.py) and that
benchmarks/bench_select.py times: greedy forward selection, then Fedorov's exchange (the best
swap over all pairs, until none improves), by direct log-determinants (numpy.linalg.slogdet) of
the information matrices: no determinant lemma, no Woodbury, no bounds.

The problem is the tool's documented one (docs/observability.md): the method's Jacobian with
length rows divided and length columns multiplied by the reach L, the identifiable (base)
parameters, the method's unknowns as nuisance (log det of the Schur complement), and the
greedy's start from an empty set regularised by a ridge of 1e-10 of the mean per-pose diagonal.
"""
from __future__ import annotations

import numpy as np

RIDGE = 1e-10


def blocks(exp, base_names):
    """Per-pose blocks [base columns | method unknowns], scaled by the reach L: (N, k, d), pb."""
    MJ = exp.jacobian(exp.simulate())
    L = exp.model.reach
    row = np.where(MJ.row_is_length, 1.0 / L, 1.0)
    col = np.array([L if p.is_length else 1.0 for p in exp.free])
    ncol = np.array([L if p.is_length else 1.0 for p in exp.unknowns])
    idx = [list(exp.names).index(b) for b in base_names]
    Jb = (MJ.robot * row[:, None] * col[None, :])[:, idx]
    Jn = MJ.unknowns * row[:, None] * ncol[None, :]
    N = exp.n_poses
    return np.concatenate([Jb, Jn], axis=1).reshape(N, MJ.rows // N, -1), len(idx)


def logdet_s(M, pb):
    """log det of the Schur complement on the base block (−inf if not positive definite)."""
    s1, l1 = np.linalg.slogdet(M)
    if M.shape[-1] == pb:
        return np.where(s1 > 0, l1, -np.inf)
    s2, l2 = np.linalg.slogdet(M[..., pb:, pb:])
    ok = (s1 > 0) & (s2 > 0)
    return np.where(ok, np.where(ok, l1, 0.0) - np.where(ok, l2, 0.0), -np.inf)


def plain(A, pb, m):
    """Greedy forward selection, then Fedorov's exchange: the best (out, in) pair each step."""
    N, k, d = A.shape
    info = np.einsum("nka,nkb->nab", A, A)
    M = RIDGE * np.trace(info.sum(axis=0)) / (N * d) * np.eye(d)
    chosen = []
    for _ in range(m):
        v = logdet_s(M[None] + info, pb)
        v[chosen] = -np.inf
        chosen.append(int(np.argmax(v)))
        M = M + info[chosen[-1]]
    current = float(logdet_s(M, pb))
    while True:
        best, swap = current + 1e-10 * max(1.0, abs(current)), None
        for pos, out in enumerate(chosen):
            v = logdet_s((M - info[out])[None] + info, pb)
            v[chosen] = -np.inf
            j = int(np.argmax(v))
            if v[j] > best:
                best, swap = float(v[j]), (pos, j)
        if swap is None:
            return chosen
        pos, j = swap
        M = M - info[chosen[pos]] + info[j]
        chosen[pos] = j
        current = float(logdet_s(M, pb))


def exact_logdet(A, pb, idx):
    """log det S of the chosen poses from the singular values of the projected base columns."""
    J = A[np.asarray(idx)].reshape(-1, A.shape[2])
    Jb, Jn = J[:, :pb], J[:, pb:]
    if Jn.shape[1]:
        U, s, _ = np.linalg.svd(Jn, full_matrices=False)
        U = U[:, s > 1e-8 * s[0]]
        Jb = Jb - U @ (U.T @ Jb)
    return 2.0 * float(np.sum(np.log(np.linalg.svd(Jb, compute_uv=False))))
