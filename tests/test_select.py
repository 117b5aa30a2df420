"""Observability indices, pose selection and `identify poses`."""
from __future__ import annotations

import json

import numpy as np
import pytest

from kinident import experiment
from kinident.analysis import Status, rank
from kinident.analysis.classify import classify
from kinident.cli import main
from kinident.design import exchange as ex
from kinident.design import select as sel
from kinident.design.indices import criterion_from_eigenvalues, logdet_pd, observability
from kinident.errors import InputError
from kinident.kinematics import tool_points
from cli_helpers import markdown_rows


def candidates(method: str, n: int, robot: str = "puma560", seed: int = 0, **options):
    return experiment(robot, method, options=options, poses=n, seed=seed)


@pytest.fixture(scope="module")
def position300():
    return candidates("position", 300)


@pytest.fixture(scope="module")
def fixed300():
    return candidates("fixed-point", 300)


@pytest.fixture
def cli():
    """`identify ...` (exit code)."""
    return main


# --- indices -------------------------------------------------------------------------------


def test_indices_of_a_hand_made_jacobian():
    # J = U diag(4, 3) Vᵀ with random orthogonal U (6x2) and V (2x2): σ = 4, 3; m = 2 poses.
    rng = np.random.default_rng(1)
    U, _ = np.linalg.qr(rng.normal(size=(6, 2)))
    V, _ = np.linalg.qr(rng.normal(size=(2, 2)))
    J = U @ np.diag([4.0, 3.0]) @ V.T
    o = observability(np.linalg.svd(J, compute_uv=False), m=2)
    assert o["O1"] == pytest.approx(np.sqrt(12.0) / np.sqrt(2.0))  # (4·3)^(1/2)/√2 = √6
    assert o["O2"] == pytest.approx(0.75)
    assert o["O3"] == pytest.approx(3.0)
    assert o["O4"] == pytest.approx(9.0 / 4.0)
    assert o["O5"] == pytest.approx(12.0 / 7.0)  # 1/(1/4 + 1/3)
    # the eigenvalue form used by the selection orders sets the same way
    lam = np.array([16.0, 9.0])
    assert criterion_from_eigenvalues(lam, "O3") == pytest.approx(3.0)
    assert criterion_from_eigenvalues(lam, "O4") == pytest.approx(9.0 / 4.0)
    assert criterion_from_eigenvalues(lam, "O5") == pytest.approx(12.0 / 7.0)
    assert criterion_from_eigenvalues(lam, "O1") == pytest.approx(np.log(144.0))


def test_rank_deficient_set_has_zero_indices():
    o = observability([2.0, 1.0, 1e-17], m=3)
    assert all(v == 0.0 for v in o.values())


def test_rank1_and_rankk_determinant_updates_equal_direct_determinants():
    # The determinant lemma the selection's gains rest on, through the Cholesky log det it uses
    # (the rank-1/rank-k update helpers were test-only and are gone):
    # log det(M + AᵀA) − log det M = log det(I_k + A M⁻¹ Aᵀ).
    rng = np.random.default_rng(2)
    B = rng.normal(size=(9, 5))
    M = B.T @ B + 0.1 * np.eye(5)
    x = rng.normal(size=5)
    direct = np.linalg.slogdet(M + np.outer(x, x))[1] - np.linalg.slogdet(M)[1]
    assert logdet_pd(M + np.outer(x, x)) - logdet_pd(M) == pytest.approx(direct, rel=1e-12)
    assert float(np.log1p(x @ np.linalg.solve(M, x))) == pytest.approx(direct, rel=1e-12)
    A = rng.normal(size=(3, 5))
    direct_k = np.linalg.slogdet(M + A.T @ A)[1] - np.linalg.slogdet(M)[1]
    assert logdet_pd(np.eye(3) + A @ np.linalg.solve(M, A.T)) == pytest.approx(direct_k, rel=1e-12)
    # a stack, and a matrix that is not positive definite
    stack = np.stack([M, M + A.T @ A])
    assert logdet_pd(stack) == pytest.approx([np.linalg.slogdet(m)[1] for m in stack], rel=1e-12)
    assert logdet_pd(-M) == -np.inf


def test_candidate_gains_equal_direct_schur_determinants(fixed300):
    # With the fixed-point method's unknown point: gains on the joint matrix (determinant lemma
    # on M and M_nn) equal log det of the projected information computed from scratch.
    c = sel.prepare_candidates(fixed300)
    chosen = list(range(0, 60, 3))
    M = ex.information(c, chosen)
    g = sel.d_gains(c, M)
    for i in (1, 7, 150, 299):
        direct = ex.logdet_schur(c, ex.information(c, chosen + [i])) - ex.logdet_schur(c, M)
        assert g[i] == pytest.approx(direct, rel=1e-8, abs=1e-10)
    # and the Schur complement is the projected Jacobian's information (σ² = its eigenvalues)
    s, r = sel.exact_sigma(c, chosen)
    S, _ = ex._schur(c, ex.information(c, chosen))
    assert r == c.pb
    assert np.sort(np.linalg.eigvalsh(S))[::-1] == pytest.approx(s ** 2, rel=1e-6)


def test_base_set_is_the_analysis_identifiable_set(fixed300):
    c = sel.prepare_candidates(fixed300)
    statuses = classify(fixed300)
    assert set(c.base_names) == {p.name for p in statuses.parameters if p.status is Status.IDENTIFIABLE}


# --- selection -----------------------------------------------------------------------------


def test_selection_beats_random_sets_and_is_near_the_continuous_bound(position300):
    s = sel.choose(position300, 20, "O1", seed=0)
    assert s.rank == len(s.base_names)
    assert s.indices_chosen["O1"] > s.random_median["O1"]
    assert s.indices_chosen["O1"] >= s.random_best["O1"]
    assert 0.9 <= s.d_efficiency <= 1.0
    assert s.d_efficiency_certified <= s.d_efficiency
    # O1 of any m-pose set is at most the continuous bound
    assert s.indices_chosen["O1"] <= s.bound_O1 * (1 + 1e-12)
    # the reported σ are the analysis' own: scale_and_reduce on the chosen poses, base columns
    S = rank.scale_and_reduce(s.experiment)
    base = [s.experiment.names.index(nm) for nm in s.base_names]
    sigma = np.linalg.svd(S.J[:, base], compute_uv=False)
    assert sigma == pytest.approx(s.sigma, rel=1e-9)


def test_chosen_poses_are_candidates_and_same_seed_same_selection(position300):
    a = sel.choose(position300, 12, "O1", seed=5)
    b = sel.choose(position300, 12, "O1", seed=5)
    assert np.array_equal(a.indices, b.indices)
    assert a.random_median == b.random_median and a.bound_logdet == b.bound_logdet
    assert len(set(a.indices.tolist())) == 12
    rows = {tuple(q) for q in position300.Q}
    assert all(tuple(q) in rows for q in a.experiment.Q)


@pytest.mark.parametrize("criterion", ["O2", "O3", "O4", "O5"])
def test_other_criteria_improve_their_own_index(position300, criterion):
    s = sel.choose(position300, 12, criterion, seed=0, design=False)
    assert s.indices_chosen[criterion] > s.random_best[criterion]


def test_continuous_design_meets_the_equivalence_theorem(position300):
    c = sel.prepare_candidates(position300)
    d = sel.continuous_design(c)
    assert d.weights.sum() == pytest.approx(1.0)
    assert np.all(d.weights >= 0)
    assert d.gap <= sel.DESIGN_TOL * c.pb


def test_nuisance_coupling_two_points_both_used():
    # One pose on a new unknown point adds nothing until a second joins it: the selection must
    # still open the second point when it pays (the continuous design gives it weight).
    cands = candidates("multi-point", 200)
    s = sel.choose(cands, 24, "O1", seed=0)
    per_point = np.bincount(s.experiment.group, minlength=2)
    assert per_point.min() >= 2
    assert s.d_efficiency >= 0.9


def test_minimum_number_of_poses_for_full_rank(fixed300):
    mr = sel.min_full_rank(fixed300)
    assert mr.count == mr.lower == 6  # (15 base parameters + 3 point coordinates) / 3 rows
    assert sel.exact_sigma(sel.prepare_candidates(fixed300), mr.indices)[1] == mr.n_base
    s = sel.choose(fixed300, 4, "O1", design=False, n_random=5)
    assert s.min_poses == 6
    assert s.warnings and "at least 6" in s.warnings[0]
    assert s.indices_chosen["O1"] == 0.0


def test_count_errors(position300):
    for count in (0, -3, 301):
        with pytest.raises(InputError):
            sel.choose(position300, count)
        with pytest.raises(InputError):  # the front door, with the candidates as an experiment
            sel.select_poses(position300, count=count)
    with pytest.raises(InputError):
        sel.choose(position300, 5, criterion="O9")
    with pytest.raises(InputError):
        sel.select_poses(position300, count=5, criterion="O9")


# --- command line ---------------------------------------------------------------------------


def test_cli_fixed_point_poses_reach_the_same_point(cli, tmp_path, capsys):
    out = tmp_path / "poses.csv"
    assert cli(["poses", "puma560", "--method", "fixed-point", "--count", "32", "--poses-out", str(out)]) == 0
    exp = experiment("puma560", "fixed-point", poses_file=str(out))
    assert exp.n_poses == 32
    p, *_ = tool_points(exp.model, exp.Q, exp.model.values, exp.rod)
    assert np.abs(p - p[0]).max() < 1e-9
    assert np.abs(p - np.array([0.6, -0.4, 0.3])).max() < 1e-9
    text = capsys.readouterr().out
    assert "D-efficiency" in text and "O5" in markdown_rows(text)


def test_cli_output_is_byte_identical_for_a_seed_and_rod_column_absolute(cli, tmp_path, capsys):
    outs = []
    for k in range(2):
        assert cli(["poses", "puma560", "--method", "multi-rod", "--candidates", "200", "--count", "16",
                    "--seed", "4", "--format", "json", "--poses-out", str(tmp_path / f"p{k}.csv"),
                    "--output", str(tmp_path / f"s{k}.json")]) == 0
        outs.append(((tmp_path / f"p{k}.csv").read_bytes(), (tmp_path / f"s{k}.json").read_bytes()))
    assert outs[0] == outs[1]
    data = json.loads(outs[0][1])
    assert data["count"] == 16 and len(data["chosen"]) == 16
    assert set(data["indices"]) == {"O1", "O2", "O3", "O4", "O5"}
    header = outs[0][0].decode().splitlines()[0]
    assert header == "q1,q2,q3,q4,q5,q6,rod"
    rods = {float(line.split(",")[-1]) for line in outs[0][0].decode().splitlines()[1:]}
    assert rods <= {0.1, 0.07}
    # feedable back: the file reads as a poses file and the candidates-file path takes it
    assert cli(["poses", "puma560", "--method", "multi-rod", "--candidates-file", str(tmp_path / "p0.csv"),
                "--count", "8", "--format", "csv"]) == 0
    assert "d_efficiency," in capsys.readouterr().out


def test_cli_errors_exit_2(cli, tmp_path, capsys):
    assert cli(["poses", "puma560", "--candidates", "50", "--count", "0"]) == 2
    assert cli(["poses", "puma560", "--candidates", "50", "--count", "51"]) == 2
    bad = tmp_path / "bad.csv"
    bad.write_text("q1,q2\n0,0\n")
    assert cli(["poses", "puma560", "--candidates-file", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("error:") == 3 and "Traceback" not in err
    assert cli(["poses", "puma560", "--method", "fixed-point", "--candidates", "100", "--count", "3"]) == 0
    err = capsys.readouterr().err
    assert "warning" in err and "at least 6" in err
    assert "\r" not in err  # no progress when stderr is not a terminal


def test_selected_fixed_point_poses_give_the_notes_table(tmp_path):
    """`identify poses ... --count 32` then `identify analyze --poses-file` on them: the notes'
    one-point table (statuses from the analysis of the chosen poses, not from the defaults)."""
    import json

    from kinident.cli import main

    poses = tmp_path / "poses.csv"
    report = tmp_path / "report.json"
    assert main(["poses", "puma560", "--method", "fixed-point", "--count", "32", "--poses-out", str(poses),
                 "--output", str(tmp_path / "summary.md")]) == 0
    assert main(["analyze", "puma560", "--method", "fixed-point", "--poses-file", str(poses), "--no-profile",
                 "--format", "json", "--output", str(report)]) == 0
    marks = {p["name"]: p["mark"] for p in json.loads(report.read_text())["parameters"]}
    assert {n for n, m in marks.items() if m == "×"} == {"a0", "d1", "alpha0", "theta1", "theta6"}
    assert {n for n, m in marks.items() if m == "◎"} == {"d3"}
    assert {n for n, m in marks.items() if m == "●"} == {"alpha5", "theta5"}
    assert sum(m == "○" for m in marks.values()) == 15
    # the rod d6 is the known length; were it unknown it would be ◎ (the scale)
    d6 = next(p for p in json.loads(report.read_text())["parameters"] if p["name"] == "d6")
    assert d6["mark"] == "=" and d6["if_free"]["mark"] == "◎"
