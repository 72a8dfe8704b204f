"""A failed qualitative claim's reason is built from the case's own numbers, never left empty."""

from __future__ import annotations

from runner.compare.verdict import Verdict
from runner.reference.qualitative import classify_against, found_in_data

ROW = {"response": "period-1", "period": 1, "max_period": 16, "settled_at_period": 412, "transient_periods": 600,
       "lyapunov_exponent": -0.0123, "lyapunov_converged": True, "chaotic": False}


def test_a_chaos_claim_on_a_settling_orbit_names_period_transient_and_exponent():
    verdict, found, judged = classify_against("chaos", ROW["response"], ROW, "response")
    assert verdict is Verdict.FAIL
    reason = found_in_data("chaos", found, ROW, "response", judged)
    assert "period-1" in reason and "period 1 after 412 forcing periods" in reason
    assert "-0.0123 1/s (converged)" in reason
    assert "transient" in reason and "412" in reason


def test_a_period_claim_says_what_period_was_found_and_no_transient_story():
    row = dict(ROW, response="period-2", period=2, settled_at_period=30)
    verdict, found, judged = classify_against("period-8", row["response"], row, "response")
    assert verdict is Verdict.FAIL
    reason = found_in_data("period-8", found, row, "response", judged)
    assert "period 2 after 30 forcing periods" in reason and "read as chaos" not in reason


def test_a_row_without_forced_numbers_gets_the_value_against_the_claim():
    reason = found_in_data("hardening", "softening", {"bend": "softening"}, "bend")
    assert reason == "the computation finds bend = softening, the source says hardening"
