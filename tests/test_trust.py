"""Calibration you can trust (issue 15), judged against an independent truth (tests/truth/).

Every method on robots the tests generate (a random MDH 6R with joint offsets and a random tip,
a random DH 6R) and on the built-ins (PUMA 560, UR5), two data sets (seeds) each, and each row
of the issue's table as its own case. A data set is a fresh true robot (0.5 mm on every a and
d, 0.05° on every α and θ; a tracker frame, a marker or a hinge where the method has them
free) measured by the method with 10 µm noise, calibrated by `identify calibrate`, and scored
at 300 random configurations within the limits (tests/truth/run.py). Each case asserts what
the issue asks (tests/truth/cases.py states every tolerance and why):

- calibrated error ≤ 1.1 × the uncalibrated error;
- lengths keep their scale: median calibrated/true over the lengths ≥ 0.1 m within 1e-3;
- no link parameter corrected beyond 10 error sizes of the prior, or a warning (item 2);
- measured error within 0.25–3 × the predicted one, or a warning.

A case that fails on the current code is marked xfail(strict) with what was observed, so that
the suite stays green and each fix flips its cases: an unexpected pass fails, and the marker
must then go. `python benchmarks/bench_trust.py` prints the whole table.
"""
from __future__ import annotations

import pytest

from truth.cases import ISSUE_ROWS, generic_cases, verdict

# Observed on the current code (commit 3aec4ec), per case: which requirements break, and the
# figures. The prediction is the tool's covariance prediction for the set it estimated (the
# calibrate report has no predicted_accuracy yet); "error sizes" are 0.5 mm or 0.05°.
EXPECTED_FAILURES = {
    "plane-ur5-horizontal-1": (
        "worse than nominal, correction beyond the prior, measured/predicted: before 1.74 mm, after 1.13 "
        "m, predicted ∞, calibrated/true − 1 +6.3e-06, d2 moved 365 error sizes, 0 warnings"),
    "plane-ur5-horizontal-2": (
        "worse than nominal, correction beyond the prior, measured/predicted: before 1.14 mm, after 404 "
        "mm, predicted ∞, calibrated/true − 1 -9.3e-06, d2 moved 578 error sizes, 0 warnings"),
    "closed-loop-generic6r": (
        "measured/predicted: before 1.06 mm, after 172.5 µm, predicted 9.2 µm, calibrated/true − 1 "
        "-2.2e-04, d2 moved 2.66 error sizes, 0 warnings"),
    "closed-loop-ur5-dh": (
        "measured/predicted: before 2.06 mm, after 273.2 µm, predicted 11.0 µm, calibrated/true − 1 "
        "-3.8e-04, d2 moved 3.79 error sizes, 0 warnings"),
    "fixed-point-generic6r": (
        "measured/predicted: before 1.04 mm, after 277.9 µm, predicted 10.1 µm, calibrated/true − 1 "
        "+3.1e-04, d2 moved 2.53 error sizes, 0 warnings"),
    "fixed-point-d6-is-the-tip": (
        "worse than nominal, scale, correction beyond the prior, measured/predicted: before 1.04 mm, "
        "after 452 mm, predicted 11.6 µm, calibrated/true − 1 +8.3e-01, a2 moved 581 error sizes, 0 "
        "warnings"),
    "position-puma-marker-near-axis-1": (
        "correction beyond the prior: before 1.8 mm, after 7.2 µm, predicted 7.9 µm, calibrated/true − 1 "
        "+3.6e-06, theta6 moved 3.34e+03 error sizes, 0 warnings"),
    "position-puma-marker-near-axis-2": (
        "correction beyond the prior: before 1.09 mm, after 8.1 µm, predicted 8.2 µm, calibrated/true − 1"
        " -6.0e-06, theta6 moved 3.2e+03 error sizes, 0 warnings"),
    "position-puma-marker-near-axis-3": (
        "correction beyond the prior: before 2.05 mm, after 7.9 µm, predicted 8.5 µm, calibrated/true − 1"
        " -1.4e-06, theta6 moved 3.35e+03 error sizes, 0 warnings"),
    "closed-loop-random-mdh-1": (
        "scale, measured/predicted: before 1.58 mm, after 554.5 µm, predicted 8.8 µm, calibrated/true − 1"
        " +1.0e-03, a2 moved 1.97 error sizes, 0 warnings"),
    "closed-loop-random-mdh-2": (
        "measured/predicted: before 683.3 µm, after 486.9 µm, predicted 15.5 µm, calibrated/true − 1 "
        "+8.8e-04, theta2 moved 1.11 error sizes, 0 warnings"),
    "position-random-dh-1": (
        "correction beyond the prior: before 2.11 mm, after 7.8 µm, predicted 7.7 µm, calibrated/true − 1"
        " +1.1e-06, d5 moved 28.5 error sizes, 0 warnings"),
    "position-random-dh-2": (
        "correction beyond the prior: before 1.57 mm, after 8.5 µm, predicted 7.9 µm, calibrated/true − 1"
        " +1.3e-06, d6 moved 133 error sizes, 0 warnings"),
    "position-base-free-tool-free-random-dh-1": (
        "correction beyond the prior: before 1.93 mm, after 9.9 µm, predicted 8.4 µm, calibrated/true − 1"
        " -1.4e-05, d5 moved 128 error sizes, 0 warnings"),
    "position-base-free-tool-free-random-dh-2": (
        "correction beyond the prior: before 1.38 mm, after 10.3 µm, predicted 8.6 µm, calibrated/true − "
        "1 +3.9e-06, d6 moved 118 error sizes, 0 warnings"),
    "fixed-point-random-dh-1": (
        "worse than nominal, scale, correction beyond the prior, measured/predicted: before 1.48 mm, "
        "after 562 mm, predicted 51.2 mm, calibrated/true − 1 -1.0e+00, theta5 moved 813 error sizes, 0 "
        "warnings"),
    "fixed-point-random-dh-2": (
        "worse than nominal, scale, correction beyond the prior, measured/predicted: before 1.4 mm, after"
        " 550 mm, predicted 47.8 mm, calibrated/true − 1 -9.8e-01, a6 moved 705 error sizes, 0 warnings"),
    "multi-point-random-dh-1": (
        "worse than nominal, scale, correction beyond the prior, measured/predicted: before 1.48 mm, "
        "after 563 mm, predicted 49.8 mm, calibrated/true − 1 -1.0e+00, a6 moved 721 error sizes, 0 "
        "warnings"),
    "multi-point-random-dh-2": (
        "worse than nominal, scale, correction beyond the prior, measured/predicted: before 1.4 mm, after"
        " 563 mm, predicted 52.8 mm, calibrated/true − 1 -1.0e+00, a6 moved 721 error sizes, 0 warnings"),
    "multi-rod-random-dh-1": (
        "correction beyond the prior: before 1.57 mm, after 17.1 µm, predicted 56.4 µm, calibrated/true −"
        " 1 +2.5e-05, d6 moved 184 error sizes, 0 warnings"),
    "multi-rod-random-dh-2": (
        "correction beyond the prior: before 1.41 mm, after 21.2 µm, predicted 56.6 µm, calibrated/true −"
        " 1 +1.4e-05, d5 moved 174 error sizes, 0 warnings"),
    "plane-random-dh-1": (
        "worse than nominal, scale: before 1.48 mm, after 498 mm, predicted 111 mm, calibrated/true − 1 "
        "-8.9e-01, a6 moved 639 error sizes, 1 warnings"),
    "plane-random-dh-2": (
        "worse than nominal, scale, correction beyond the prior, measured/predicted: before 1.4 mm, after"
        " 563 mm, predicted 124 mm, calibrated/true − 1 -1.0e+00, a6 moved 721 error sizes, 0 warnings"),
    "closed-loop-random-dh-1": (
        "exit 2: identify calibrate: error: data.csv: the loop does not close: off by up to 364 mm and "
        "994.5 mrad on the nominal model, more than 0.1·L = 166.1 mm or 0.1"),
    "closed-loop-random-dh-2": (
        "exit 2: identify calibrate: error: data.csv: the loop does not close: off by up to 366 mm and "
        "994.9 mrad on the nominal model, more than 0.1·L = 166.1 mm or 0.1"),
    "fixed-point-puma560-1": (
        "measured/predicted: before 1.64 mm, after 121.9 µm, predicted 17.1 µm, calibrated/true − 1 "
        "+1.5e-05, d5 moved 2.05 error sizes, 0 warnings"),
    "fixed-point-puma560-2": (
        "measured/predicted: before 866.7 µm, after 95.0 µm, predicted 19.1 µm, calibrated/true − 1 "
        "+1.5e-05, a2 moved 1.09 error sizes, 0 warnings"),
    "multi-point-puma560-1": (
        "measured/predicted: before 1.64 mm, after 123.7 µm, predicted 13.2 µm, calibrated/true − 1 "
        "-2.9e-05, d5 moved 2.05 error sizes, 0 warnings"),
    "multi-point-puma560-2": (
        "measured/predicted: before 866.7 µm, after 95.7 µm, predicted 13.5 µm, calibrated/true − 1 "
        "+2.0e-05, a2 moved 1.08 error sizes, 0 warnings"),
    "plane-puma560-1": (
        "worse than nominal, correction beyond the prior, measured/predicted: before 1.64 mm, after 47.8 "
        "mm, predicted ∞, calibrated/true − 1 +9.0e-06, d2 moved 95 error sizes, 0 warnings"),
    "plane-puma560-2": (
        "worse than nominal, measured/predicted: before 866.7 µm, after 5.03 mm, predicted ∞, "
        "calibrated/true − 1 -1.2e-05, d2 moved 9.36 error sizes, 0 warnings"),
    "closed-loop-puma560-1": (
        "scale, measured/predicted: before 1.64 mm, after 1.21 mm, predicted 177.0 µm, calibrated/true − "
        "1 +2.4e-03, a2 moved 3.35 error sizes, 0 warnings"),
    "closed-loop-puma560-2": (
        "worse than nominal, scale, measured/predicted: before 866.7 µm, after 1.06 mm, predicted 153.3 "
        "µm, calibrated/true − 1 +2.2e-03, d4 moved 1.85 error sizes, 0 warnings"),
    "fixed-point-ur5-1": (
        "measured/predicted: before 1.74 mm, after 108.0 µm, predicted 11.0 µm, calibrated/true − 1 "
        "-6.7e-06, d5 moved 1.99 error sizes, 0 warnings"),
    "fixed-point-ur5-2": (
        "measured/predicted: before 1.14 mm, after 92.5 µm, predicted 10.0 µm, calibrated/true − 1 "
        "-3.6e-06, a3 moved 1.1 error sizes, 0 warnings"),
    "multi-point-ur5-1": (
        "measured/predicted: before 1.74 mm, after 103.8 µm, predicted 7.8 µm, calibrated/true − 1 "
        "-1.9e-05, d5 moved 1.99 error sizes, 0 warnings"),
    "multi-point-ur5-2": (
        "measured/predicted: before 1.14 mm, after 95.1 µm, predicted 7.8 µm, calibrated/true − 1 "
        "-4.5e-06, a3 moved 1.1 error sizes, 0 warnings"),
    "plane-ur5-1": (
        "measured/predicted: before 1.74 mm, after 105.3 µm, predicted 20.0 µm, calibrated/true − 1 "
        "+2.9e-05, d5 moved 1.97 error sizes, 0 warnings"),
    "plane-ur5-2": (
        "measured/predicted: before 1.14 mm, after 93.4 µm, predicted 19.1 µm, calibrated/true − 1 "
        "-4.2e-06, a3 moved 1.1 error sizes, 0 warnings"),
    "closed-loop-ur5-1": (
        "scale, measured/predicted: before 1.74 mm, after 1.01 mm, predicted 10.6 µm, calibrated/true − 1"
        " +1.3e-03, a2 moved 1.68 error sizes, 0 warnings"),
    "closed-loop-ur5-2": (
        "scale, measured/predicted: before 1.14 mm, after 774.5 µm, predicted 10.8 µm, calibrated/true − "
        "1 +1.1e-03, a3 moved 1.98 error sizes, 0 warnings"),
}


def _param(case):
    reason = EXPECTED_FAILURES.get(case.name)
    marks = [pytest.mark.xfail(strict=True, reason=f"issue 15: {reason}")] if reason else []
    return pytest.param(case, id=case.name, marks=marks)


@pytest.mark.parametrize("case", [_param(c) for c in ISSUE_ROWS])
def test_issue_table_row(case):
    _, outcome = case.run()
    broken = verdict(outcome)
    assert not broken, "; ".join(broken)


@pytest.mark.parametrize("case", [_param(c) for c in generic_cases()])
def test_every_method(case):
    _, outcome = case.run()
    broken = verdict(outcome)
    assert not broken, "; ".join(broken)


def test_expected_failures_name_real_cases():
    """Every marker belongs to a case of this file (a renamed case must not leave one behind)."""
    names = {c.name for c in (*ISSUE_ROWS, *generic_cases())}
    assert set(EXPECTED_FAILURES) <= names
