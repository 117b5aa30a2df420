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
must then go (none is marked now). `python benchmarks/bench_trust.py` prints the whole table.
"""
from __future__ import annotations

import pytest

from truth.cases import ISSUE_ROWS, generic_cases, verdict

# Cases that fail on the current code, by name, with what was observed: each is marked
# xfail(strict), so that a fix flips it and the marker must go. None is left: the 41 cases that
# failed on commit 3aec4ec (the issue's table, and every joint-readings method on the DH arm and
# the built-ins) hold since the calibration decides what it estimates on the structure, fits
# under the tolerance prior, predicts its floor and warns where it cannot do well.
EXPECTED_FAILURES: dict[str, str] = {}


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
