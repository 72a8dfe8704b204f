"""A harmonic-balance continuation that fails at one frequency keeps the time-domain sweep and reports the gap."""

from __future__ import annotations

import numpy as np
import pytest

from runner.analysis import mhbm
from runner.kinds import get_kind

STUDY = {
    "name": "gap", "kind": "frequency_sweep",
    "model": {"inertia": 1.0, "damping": 0.1, "torque": {"law": "polynomial", "a": 1.0, "y": 0.1}},
    "forcing": {"amplitude": 0.1},
    "frequencies": {"start": 0.6, "stop": 1.6, "num": 6},
    "integration": {"steps_per_period": 32, "settle_periods": 60, "initial_settle_periods": 100,
                    "settle_tol": 1e-3, "measure_periods": 2},
    "hbm": {"one_term": False, "harmonics": 3},
}
WINDOW = (1.00, 1.02)  # Newton is made to fail for predicted frequencies in here


def _failing_correct(original):
    def correct(hb, Y_pred, tangent, scale, tol, max_iter=10):
        if WINDOW[0] <= Y_pred[-1] * scale[-1] <= WINDOW[1]:
            return None
        return original(hb, Y_pred, tangent, scale, tol, max_iter)
    return correct


def _run():
    kind = get_kind("frequency_sweep")
    return kind.run_batch([kind.Study.model_validate(STUDY)])[0]


def test_a_failed_frequency_is_a_gap_and_the_branch_goes_on(monkeypatch):
    clean = _run()
    monkeypatch.setattr(mhbm, "_correct", _failing_correct(mhbm._correct))
    solve = mhbm.HarmonicBalance.solve

    def failing_solve(self, w, guess=None, tol=1e-12, max_iter=50):
        if WINDOW[0] <= w <= WINDOW[1]:
            raise RuntimeError(f"harmonic balance did not converge at w = {w}")
        return solve(self, w, guess, tol, max_iter)
    monkeypatch.setattr(mhbm.HarmonicBalance, "solve", failing_solve)
    result = _run()
    assert not isinstance(result, Exception)
    s, table = result.scalars, result.trajectory.columns
    assert clean.scalars["hbm_gaps"] == 0 and s["hbm_gaps"] >= 1
    assert WINDOW[0] - 0.02 <= s["hbm_gap_first"] <= WINDOW[1]
    hb = table["forcing_frequency"][table["curve"] == "hbm_H3"]
    assert hb.min() < WINDOW[0] and hb.max() > WINDOW[1] + 0.01  # restarted past the gap, to the end
    assert not np.any((hb > WINDOW[0] + 1e-9) & (hb < WINDOW[1] - 1e-9))
    for d in ("up", "down"):  # the sweep is untouched by the continuation's failure
        rows = table["curve"] == f"sweep_{d}"
        clean_rows = clean.trajectory.columns["curve"] == f"sweep_{d}"
        np.testing.assert_array_equal(table["amplitude"][rows], clean.trajectory.columns["amplitude"][clean_rows])


def test_a_continuation_that_fails_everywhere_keeps_the_sweep(monkeypatch):
    def never(self, w, guess=None, tol=1e-12, max_iter=50):
        raise RuntimeError(f"harmonic balance did not converge at w = {w}")
    monkeypatch.setattr(mhbm.HarmonicBalance, "solve", never)
    result = _run()
    assert not isinstance(result, Exception)
    s, table = result.scalars, result.trajectory.columns
    assert "continuation failed" in s["hbm_error"] and s["hbm_gaps"] >= 1
    assert set(table["curve"]) == {"sweep_up", "sweep_down"}
    assert np.all(np.isfinite(table["amplitude"]))
