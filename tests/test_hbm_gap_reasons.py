"""A harmonic-balance gap reaches the claims' reasons and the study report, with what it means for each claim.

The gap is made real inside `cjoint run` (in-process with --workers 1): Newton is made to fail
for frequencies in a window, so the continuation records the gap and restarts past it; the
sweep, the store, verdicts.json and report.html are the real ones.
"""

from __future__ import annotations

import json

import pytest

from runner.analysis import mhbm
from runner.cli import main
from runner.reference.computation_notes import computation_notes, rests_on_continuation

WINDOW = (1.00, 1.02)
STUDY = """\
name: gapped
kind: frequency_sweep
reference: claims.yaml
model: {inertia: 1.0, damping: 0.1, torque: {law: polynomial, a: 1.0, y: 0.1}}
forcing: {amplitude: 0.1}
frequencies: {start: 0.6, stop: 1.6, num: 6}
integration: {steps_per_period: 32, settle_periods: 60, initial_settle_periods: 100, settle_tol: 1.0e-3,
              measure_periods: 2}
hbm: {one_term: false, harmonics: 3}
"""
CLAIMS = """\
study: gapped
source: a test
claims:
  - {id: no_jump, type: qualitative, source: "weak forcing", quantity: jump, expected: false}
  - {id: peak, type: scalar, source: "a made-up value", quantity: amplitude_max, value: 9.0, unit: rad, rtol: 0.01}
  - {id: fold, type: scalar, source: "a made-up fold", quantity: jump_up_fold_mhbm, value: 1.0, unit: rad/s,
     rtol: 0.01}
"""


@pytest.fixture(scope="module")
def gapped(tmp_path_factory):
    base = tmp_path_factory.mktemp("gap")
    (base / "reference").mkdir()
    (base / "reference" / "claims.yaml").write_text(CLAIMS)
    (base / "gapped.yaml").write_text(STUDY)
    solve, correct = mhbm.HarmonicBalance.solve, mhbm._correct

    def failing_solve(self, w, guess=None, tol=1e-12, max_iter=50):
        if WINDOW[0] <= w <= WINDOW[1]:
            raise RuntimeError(f"harmonic balance did not converge at w = {w}")
        return solve(self, w, guess, tol, max_iter)

    def failing_correct(hb, Y_pred, tangent, scale, tol, max_iter=10):
        if WINDOW[0] <= Y_pred[-1] * scale[-1] <= WINDOW[1]:
            return None
        return correct(hb, Y_pred, tangent, scale, tol, max_iter)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(mhbm.HarmonicBalance, "solve", failing_solve)
        mp.setattr(mhbm, "_correct", failing_correct)
        code = main(["run", str(base / "gapped.yaml"), "--out", str(base / "out"), "--reference",
                     str(base / "reference"), "-q", "--workers", "1"])
    assert code == 0
    return base / "out" / "gapped"


def test_every_claim_on_a_gapped_case_names_the_gap_and_what_it_means(gapped):
    claims = {c["claim"]: c for c in json.loads((gapped / "verdicts.json").read_text())["claims"]}
    for claim in claims.values():
        reason = claim["reason"]
        assert "H = 3 harmonic-balance continuation failed to converge at ω = 1" in reason, reason
        assert "and restarted at ω = 1.0" in reason and "no fold is read across it" in reason
    # a claim on the time-domain sweep does not depend on the hole; one on the continuation's fold may lack it
    assert "amplitude_max comes from the time-domain sweep, which ran in full" in claims["peak"]["reason"]
    assert "jump_up_fold_mhbm comes from that continuation: a fold inside the hole is missing" in claims["fold"]["reason"]
    assert claims["no_jump"]["verdict"] == "pass"  # the note qualifies a verdict, it does not change it


def test_the_report_lists_the_incomplete_computation_and_the_failed_claims_say_it(gapped):
    page = (gapped / "report.html").read_text()
    assert "Where the computation is incomplete" in page
    section = page.split("Where the computation is incomplete", 1)[1]
    assert "failed to converge at ω = 1" in section and "the time-domain sweep ran in full" in section
    finding = page.split("Where the source disagrees with the computed physics", 1)[1]
    assert "amplitude_max comes from the time-domain sweep" in finding


def test_notes_from_a_row():
    assert computation_notes({"hbm_gaps": 0}) == [] and computation_notes({}) == []
    whole = computation_notes({"hbm_gaps": 1, "hbm_harmonics": 9, "hbm_error": "H = 9 continuation failed: x"},
                              "jump_down_minus_fold")
    assert "H = 9 harmonic-balance continuation failed as a whole" in whole[0] and "gave nothing here" in whole[0]
    assert rests_on_continuation("jump_up_fold_mhbm") and not rests_on_continuation("hbm_fold_low")
