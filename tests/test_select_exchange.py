"""The selection is never beaten by the plain algorithm (issue 8): greedy forward selection then
Fedorov's exchange, written independently of kinident.design (tests/plain_fedorov.py). Both are
compared by the exact log det of the projected Jacobian of the chosen poses (singular values),
to 1e-9 relative.
"""
from __future__ import annotations

import pytest

from kinident import experiment
from kinident.design import select as sel
from plain_fedorov import blocks, exact_logdet, plain

CASES = [("position", s) for s in (0, 1, 2)] + [("fixed-point", s) for s in (0, 1)] + \
        [("pose", s) for s in (0, 1)] + [("plane", 0)]


@pytest.mark.parametrize("method, seed", CASES)
def test_never_beaten_by_plain_greedy_and_fedorov(method, seed):
    exp = experiment("puma560", method, poses=300, seed=seed)
    s = sel.choose(exp, 20, "O1", seed=seed, n_random=0)
    A, pb = blocks(exp, s.base_names)
    ours = exact_logdet(A, pb, s.indices)
    theirs = exact_logdet(A, pb, plain(A, pb, 20))
    assert ours >= theirs - 1e-9 * abs(theirs), (method, seed, ours, theirs)
