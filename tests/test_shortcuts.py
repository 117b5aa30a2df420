"""What is done faster must be what was done before: each shortcut against the long way.

- a calibration's decision kept with the experiment (calibrate.kept_decision) gives the report
  a fresh experiment gives, and is kept only for the same poses and readings;
- `first_order` (the check at the calibrated robot) has analyze's rank and ○ set;
- the predicted accuracy from a shared Jacobian basis is the one computed alone, and its
  percentile numpy's.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

import kinident
from kinident.analysis import Status, analyze, first_order
from kinident.design.accuracy import jacobian_basis, predict_accuracy, validation_poses
from kinident.estimation import fit_parameters
from kinident.estimation.simulate import perturb, simulate
from kinident.io.quantities import Sizes

ERR = Sizes(1e-3, np.radians(0.1))


def _data(robot, method, seed, **kw):
    exp = kinident.experiment(robot, method, poses=40, seed=seed, **kw)
    rng = np.random.default_rng(seed)
    return simulate(exp, perturb(exp, ERR, rng), (2e-5, 2e-5), rng)


def _report(cal) -> str:
    return json.dumps(cal.to_dict(), sort_keys=True, default=str)


def test_a_kept_decision_gives_the_report_of_a_fresh_experiment(tmp_path):
    data_exp, obs = _data("ur10", "position", 1)
    path = tmp_path / "d.csv"
    from kinident.estimation.data import data_text
    path.write_text(data_text(data_exp, obs))
    plan = kinident.plan("ur10", "position")
    first = kinident.calibrate(plan, str(path))
    again = kinident.calibrate(plan, str(path))  # the decision is kept: the same object
    assert again.analysis is first.analysis
    fresh = kinident.calibrate(kinident.plan("ur10", "position"), str(path))
    assert fresh.analysis is not first.analysis and _report(again) == _report(fresh) == _report(first)
    other_exp, other_obs = _data("ur10", "position", 2)
    path.write_text(data_text(other_exp, other_obs))  # other poses: decided again
    assert kinident.calibrate(plan, str(path)).analysis is not first.analysis


def test_the_decision_is_kept_for_the_same_readings_only():
    data_exp, obs = _data("puma560", "fixed-point", 3)
    a = kinident.calibrate(data_exp, kinident.Measurements.of(data_exp, obs))
    b = kinident.calibrate(data_exp, kinident.Measurements.of(data_exp, obs))
    assert b.analysis is a.analysis
    moved = data_exp.subset(np.arange(data_exp.n_poses - 1))  # another experiment: its own memo
    c = kinident.calibrate(moved, kinident.Measurements.of(moved, obs.subset(np.arange(data_exp.n_poses - 1))))
    assert c.analysis is not a.analysis


@pytest.mark.parametrize("robot, method, options", [("puma560", "position", {}), ("puma560", "fixed-point", {}),
                                                    ("ur5", "position", {"base": "free", "tool": "free"}),
                                                    ("puma560", "plane", {}), ("scara", "pose", {})])
def test_first_order_has_the_rank_and_identifiable_set_of_analyze(robot, method, options):
    exp = kinident.experiment(robot, method, options, poses=30, seed=4)
    full = analyze(exp, profiles=False)
    light = first_order(exp)
    assert light.rank == full.rank
    assert ({p.name for p in light.parameters if p.status is Status.IDENTIFIABLE}
            == {p.name for p in full.parameters if p.status is Status.IDENTIFIABLE})


@pytest.mark.parametrize("method", ["position", "fixed-point"])
def test_a_shared_basis_predicts_what_each_prediction_computes_alone(method):
    exp = kinident.experiment("puma560", method, poses=40, seed=1)
    names = fit_parameters(analyze(exp, profiles=False)).names
    QV = validation_poses(exp.model, 300, 0)
    shared = jacobian_basis(exp, (2e-5, 2e-5), QV)
    for est, kw in ((names, {"prior": exp.prior_sd(names)}), ((), {"samples": 2})):
        alone = predict_accuracy(exp, est, (2e-5, 2e-5), QV, 0, **kw)
        with_basis = predict_accuracy(exp, est, (2e-5, 2e-5), None, 0, basis=shared, **kw)
        assert with_basis.rms == pytest.approx(alone.rms, rel=1e-12)  # the same columns, to rounding
        assert with_basis.p95 == pytest.approx(alone.p95, rel=1e-12)
        assert with_basis.held == alone.held


@pytest.mark.parametrize("n", [1, 2, 3, 21, 401, 1000, 40_000])
@pytest.mark.parametrize("q", [0, 2.5, 50, 95, 99.9, 100])
def test_the_partitioned_percentile_is_numpys(n, q):
    from kinident.design.accuracy import percentile
    x = np.random.default_rng(n).standard_normal(n)
    assert percentile(x.copy(), q) == np.percentile(x, q)  # exactly: numpy's interpolation of the same order statistics


@pytest.mark.parametrize("V, held, rep", [(1, 0, False), (130, 3, True), (300, 2, False), (257, 0, True)])
def test_the_blocked_sample_norms_are_the_whole_array_norms(V, held, rep):
    from kinident.design.accuracy import _sample_norms
    rng = np.random.default_rng(V)
    k, S = 5, 64
    Je, W = rng.standard_normal((3 * V, k)), rng.standard_normal((k, S))
    Mh, Wh = (rng.standard_normal((3 * V, held)), rng.standard_normal((held, S))) if held else (None, None)
    R = rng.standard_normal((V, 3, S)) if rep else None
    E = (Je @ W).reshape(V, 3, S)  # the long way: one (3V × S) array
    if held:
        E = E + (Mh @ Wh).reshape(V, 3, S)
    if rep:
        E = E + R
    # rel 1e-12: the blocks multiply the same rows, only BLAS's summation order may differ
    np.testing.assert_allclose(_sample_norms(Je, W, Mh, Wh, R, V), np.linalg.norm(E, axis=1).reshape(-1), rtol=1e-12)


def test_one_blas_thread_inside_the_block_and_the_threads_restored_after():
    from threadpoolctl import threadpool_info, threadpool_limits

    from kinident.blas import single_thread_blas

    def threads():  # threadpoolctl's own fresh scan, not the controller single_thread_blas keeps
        return [d["num_threads"] for d in threadpool_info() if d["user_api"] == "blas"]

    with threadpool_limits(limits=2, user_api="blas"):  # two threads before, whatever the machine has
        assert threads() and set(threads()) == {2}
        with single_thread_blas():
            assert set(threads()) == {1}
            with single_thread_blas():
                assert set(threads()) == {1}
            assert set(threads()) == {1}
        assert set(threads()) == {2}


def test_a_pickled_experiment_leaves_its_kept_decisions_behind():
    import pickle

    data_exp, obs = _data("puma560", "position", 5)
    kinident.calibrate(data_exp, kinident.Measurements.of(data_exp, obs))
    assert data_exp.memo
    copy = pickle.loads(pickle.dumps(data_exp))
    assert copy.memo == {} and np.array_equal(copy.Q, data_exp.Q) and copy.names == data_exp.names


def test_measurements_of_another_prior_are_decided_afresh():
    from dataclasses import replace

    data_exp, obs = _data("puma560", "position", 6)
    a = kinident.calibrate(data_exp, kinident.Measurements.of(data_exp, obs))
    looser = replace(data_exp, prior=Sizes(1e-2, np.radians(1.0)))  # the same poses, another prior
    b = kinident.calibrate(data_exp, kinident.Measurements.of(looser, obs))
    assert b.analysis is not a.analysis


@pytest.mark.parametrize("sa, sb, axis", [((5, 3), (5, 3), -1), ((1, 3), (7, 3), -1), ((3,), (4, 3), -1), ((3,), (3,), -1),
                                          ((6, 3, 4), (6, 3, 1), 1)])
def test_cross_is_numpys_to_the_bit(sa, sb, axis):
    from kinident.model.rotations import cross
    rng = np.random.default_rng(len(sa) + sb[0])
    a, b = rng.standard_normal(sa), rng.standard_normal(sb)
    assert np.array_equal(cross(a, b, axis=axis), np.cross(a, b, axis=axis))  # the same products, same order


@pytest.mark.parametrize("robot, n", [("puma560", 700), ("scara", 300)])
def test_the_jacobian_block_by_block_is_the_one_block_jacobian(monkeypatch, robot, n):
    import sys

    r = kinident.load_robot(robot)
    Q = np.random.default_rng(0).uniform(r.limits[:, 0], r.limits[:, 1], (n, r.n))
    whole = kinident.jacobian(r, Q, "pose")
    monkeypatch.setattr(sys.modules["kinident.kinematics.jacobian"], "BLOCK_BYTES", 1)  # 256-pose blocks
    assert np.array_equal(kinident.jacobian(r, Q, "pose"), whole)


@pytest.mark.parametrize("robot, method, n", [("puma560", "position", 200), ("puma560", "fixed-point", 100),
                                              ("scara", "pose", 100), ("puma560", "plane", 64)])
def test_refit_poses_of_repeated_names_are_those_of_the_repeated_columns(robot, method, n):
    from kinident.analysis import rank
    from kinident.analysis.doptimal import greedy, pose_blocks
    from kinident.analysis.refit_poses import MARGIN, refit_poses, spread_poses

    exp = kinident.experiment(robot, method, poses=n, seed=3)
    names = [nm for k, nm in enumerate(exp.names) if k % 5]
    given = names * 3 + names[: len(names) // 2]  # as finite.run gives them: once per test, unevenly here
    got = refit_poses(exp, given)
    # the long way: every repeat its own column of the greedy's blocks
    rows = spread_poses(exp)
    cand = exp.subset(rows) if rows.size < exp.n_poses else exp
    pos = {nm: k for k, nm in enumerate(exp.names)}
    base = np.array(sorted(pos[nm] for nm in given), dtype=int)
    A, rn, _ = pose_blocks(rank.scale_and_reduce(cand).J_full, base, len(exp.names), cand.n_poses)
    chosen, full = greedy(A, base.size, rn, MARGIN)
    assert got.full_rank == full
    if len(chosen) < cand.n_poses:
        assert np.array_equal(got.exp.Q, exp.Q[rows[np.sort(chosen)]])
    else:
        assert got.exp.n_poses == cand.n_poses


def test_the_packed_information_block_by_block_is_the_whole_products(monkeypatch):
    import sys

    from kinident.design.exchange import packed_information, prepare_candidates

    exp = kinident.experiment("puma560", "pose", poses=700, seed=1)
    monkeypatch.setattr(sys.modules["kinident.design.exchange"], "PACK_CHUNK", 128)  # 6 blocks, the last short
    cand = prepare_candidates(exp)
    F, iu = packed_information(cand)
    whole = np.einsum("nka,nkb->nab", cand.A, cand.A)[:, iu[0], iu[1]]
    assert np.array_equal(F, whole)


def test_the_basis_is_at_the_poses_predict_accuracy_draws():
    from kinident.design.accuracy import VALIDATION_POSES

    exp = kinident.experiment("puma560", "position", poses=20, seed=2)
    assert np.array_equal(jacobian_basis(exp, (2e-5, 2e-5), seed=9).QV, validation_poses(exp.model, VALIDATION_POSES, 9))


@pytest.mark.parametrize("n, k", [(1, 1), (300, 3), (200, 6), (50, 8)])
def test_the_stacked_cholesky_log_determinant_is_numpys(n, k):
    from kinident.analysis.doptimal import logdet_pd
    rng = np.random.default_rng(n + k)
    Y = rng.standard_normal((n, k, k + 2))
    G = np.eye(k) + Y @ np.swapaxes(Y, 1, 2)
    G[::5] *= -1.0  # not positive definite: -inf (whatever the sign of its determinant)
    expect = np.linalg.slogdet(G)[1]
    expect[::5] = -np.inf
    # rel 1e-12: a column-by-column Cholesky against LAPACK's LU, ~k² roundings of O(1) entries
    np.testing.assert_allclose(logdet_pd(G), expect, rtol=1e-12)
