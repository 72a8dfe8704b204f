"""Comparisons: the tolerance tube, scalar tolerances, and claims verdicts on stored results.

The tube is checked against a brute-force construction of the swept rectangle, and
its behaviour on the four situations of issue 6 (identical, shifted in x, noisy in y,
zero crossings under a relative tolerance). Claims are judged on a real study folder
(Parquet written by runner.store) with values whose verdicts are known by construction.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from runner.reference.claims_file import QualitativeClaim, ScalarClaim, SeriesClaim, TrendClaim, OrderingClaim
from runner.compare import ScalarTolerance, TubeTolerance, Verdict, compare_scalar, compare_trajectory, tube
from runner.reference.evaluate import StudyResults, classify_against, evaluate_claim
from runner.store import StudyStore

T = np.linspace(0.0, 10.0, 2001)  # 5 ms grid
Y = np.sin(2 * np.pi * 0.5 * T)  # period 2 s, 5 zero crossings


# -- tube -------------------------------------------------------------------------------
def test_identical_series_pass_with_zero_deviation():
    r = compare_trajectory(T, Y, T, Y, TubeTolerance(atol=1e-12))
    assert r.verdict is Verdict.PASS
    assert r.worst_deviation == 0.0 and r.fraction_outside == 0.0 and r.n_points == T.size


def test_shift_beyond_xtol_fails_and_within_passes():
    """A pulse (flat at both ends, so the clipped window at the ends plays no part) moved in time."""
    sigma = 0.5

    def pulse(shift: float) -> np.ndarray:
        return np.exp(-(((T - 5 - shift) / sigma) ** 2))

    tol = TubeTolerance(xtol=0.05, atol=1e-3)
    slope = np.sqrt(2) / sigma * np.exp(-0.5)  # max |dy/dt|: a shift s moves y by up to slope*s
    inside = compare_trajectory(T, pulse(0), T, pulse(0.04), tol)
    outside = compare_trajectory(T, pulse(0), T, pulse(0.08), tol)
    assert inside.verdict is Verdict.PASS
    assert outside.verdict is Verdict.FAIL
    # the worst excess is where the slope is steepest: slope * (0.08 - 0.05) minus the y tolerance
    assert outside.worst_deviation == pytest.approx(slope * 0.03 - 1e-3, rel=0.05)
    assert 0 < outside.fraction_outside < 1


def test_step_event_moved_by_less_than_xtol_passes_with_tight_y_tolerance():
    t = np.linspace(0, 2, 401)
    ref = (t >= 1.0).astype(float)
    late = (t >= 1.02).astype(float)
    assert compare_trajectory(t, ref, t, late, TubeTolerance(xtol=0.03, atol=1e-6)).verdict is Verdict.PASS
    assert compare_trajectory(t, ref, t, late, TubeTolerance(xtol=0.01, atol=1e-6)).verdict is Verdict.FAIL


def test_noise_under_the_y_tolerance_passes_and_above_fails():
    noise = np.random.default_rng(6).uniform(-1, 1, T.size)
    tol = TubeTolerance(atol=1e-3)
    assert compare_trajectory(T, Y, T, Y + 0.9e-3 * noise, tol).verdict is Verdict.PASS
    loud = compare_trajectory(T, Y, T, Y + 3e-3 * noise, tol)
    assert loud.verdict is Verdict.FAIL
    assert loud.worst_deviation <= 2e-3 + 1e-15  # |noise| <= 3e-3, tube half-height 1e-3


def test_zero_crossings_do_not_fail_through_a_relative_only_tolerance():
    """Float noise at a zero crossing is infinitely far outside a purely local relative band; the floor fixes it."""
    wobble = Y + 1e-9 * np.random.default_rng(1).standard_normal(T.size)
    for tol in (TubeTolerance(rtol=1e-6, relative_to="local"), TubeTolerance(rtol=1e-6, relative_to="range")):
        assert compare_trajectory(T, Y, T, wobble, tol).verdict is Verdict.PASS, tol
    # the band without the floor: exactly what would fail at the crossings
    naive = compare_trajectory(T, Y, T, wobble, TubeTolerance(rtol=1e-6, relative_to="local", floor=0.0))
    assert naive.verdict is Verdict.FAIL
    assert np.all(np.abs(np.sin(np.pi * naive.x[naive.deviation > 0])) < 1e-2)  # only near the zeros
    # and a real change of 1 % is still caught by the local relative tolerance
    assert compare_trajectory(T, Y, T, 1.01 * Y, TubeTolerance(rtol=1e-3, relative_to="local")).verdict is Verdict.FAIL


def test_tube_bounds_equal_the_brute_force_swept_rectangle():
    rng = np.random.default_rng(3)
    x_ref = np.cumsum(rng.uniform(0.01, 0.2, 200))
    y_ref = np.cumsum(rng.normal(size=200))
    tol = TubeTolerance(xtol=0.3, atol=0.05, rtol=0.01)
    at = np.linspace(x_ref[0], x_ref[-1], 300)
    band = tube(x_ref, y_ref, tol, at=at)
    h = tol.half_height(y_ref)
    for k in range(0, at.size, 7):
        # the window [x - xtol, x + xtol] sampled densely, plus its ends and every reference vertex in it
        a, b = max(at[k] - tol.xtol, x_ref[0]), min(at[k] + tol.xtol, x_ref[-1])
        s = np.concatenate([np.linspace(a, b, 5001), x_ref[(x_ref >= a) & (x_ref <= b)]])
        lo, hi = np.interp(s, x_ref, y_ref - h), np.interp(s, x_ref, y_ref + h)
        assert band.lower[k] == pytest.approx(lo.min(), abs=1e-12)
        assert band.upper[k] == pytest.approx(hi.max(), abs=1e-12)


def test_uncovered_range_and_nan_are_not_comparable():
    tol = TubeTolerance(atol=1e-3)
    assert compare_trajectory(T, Y, T[: T.size // 2], Y[: T.size // 2], tol).verdict is Verdict.NOT_COMPARABLE
    bad = Y.copy()
    bad[10] = np.nan
    r = compare_trajectory(T, Y, T, bad, tol)
    assert r.verdict is Verdict.NOT_COMPARABLE and "non-finite" in r.reason


def test_scalar_tolerance_is_assert_allclose():
    tol = ScalarTolerance(atol=1e-3, rtol=1e-2)
    for actual, expected in [(1.0105, 1.0), (1.0115, 1.0), (-0.0009, 0.0), (0.0011, 0.0), (101.0, 100.0)]:
        ok = np.isclose(actual, expected, rtol=1e-2, atol=1e-3)
        assert (compare_scalar(actual, expected, tol).verdict is Verdict.PASS) == ok, (actual, expected)
    assert compare_scalar(math.nan, 1.0, tol).verdict is Verdict.NOT_COMPARABLE
    assert compare_scalar(None, 1.0, tol).verdict is Verdict.NOT_COMPARABLE


# -- claims on a stored study -----------------------------------------------------------
@pytest.fixture()
def study(tmp_path):
    """Four cases of a made-up forced study: parameters, scalars and classification columns as kinds write them."""
    store = StudyStore(tmp_path / "results", "forced")
    store.prepare()
    freq = [1.0, 1.5, 2.0, 2.5]
    amplitude = [0.2, 0.5, 1.1, 1.78]
    rows, units = [], {"forcing.frequency": "rad/s", "amplitude": "rad", "amplitude_low": "rad"}
    for i, w in enumerate(freq):
        t = np.linspace(0, 20, 401)
        store.write_case(i, t, {"theta": amplitude[i] * np.cos(w * t)}, {"theta": "rad"},
                         {"case": i, "scalars": {"amplitude": 0, "amplitude_low": 0, "period": 0, "chaotic": 0,
                                                 "jump_up_frequency": 0, "response": 0}})
        rows.append({"case": i, "status": "ok", "error": "", "wall_time_s": 0.1, "cached": False, "key": f"k{i}",
                     "forcing.frequency": w, "model.torque.law": "polynomial", "amplitude": amplitude[i],
                     "amplitude_low": amplitude[i] / 2, "period": [1, 1, 2, 0][i], "chaotic": [False, False, False, True][i],
                     "jump_up_frequency": [math.nan, math.nan, 2.1, 2.1][i],
                     "response": ["period-1", "period-1", "period-2", "not periodic"][i]})
    store.write_manifest(rows, units, {"study": "forced", "kind": "made_up", "swept": ["forcing.frequency"]})
    return StudyResults(store.dir)


def _scalar(**kw):
    return ScalarClaim(id="c", type="scalar", source="thesis", **kw)


def test_scalar_claim_with_unit_conversion_and_case_selection(study):
    hit = evaluate_claim(study, _scalar(quantity="amplitude", value=1.78, unit="rad", rtol=0.01,
                                        where={"forcing.frequency": 2.5}))
    assert hit.verdict is Verdict.PASS and hit.worst_deviation == pytest.approx(0.0, abs=1e-12)
    deg = evaluate_claim(study, _scalar(quantity="amplitude", value=math.degrees(1.1), unit="deg", rtol=1e-6,
                                        where={"frequency": "2 rad/s"}))  # short column name, value with unit
    assert deg.verdict is Verdict.PASS
    miss = evaluate_claim(study, _scalar(quantity="amplitude", value=0.8, unit="rad", rtol=0.05,
                                         where={"forcing.frequency": 2.5}))
    assert miss.verdict is Verdict.FAIL and miss.worst_deviation == pytest.approx(0.98)
    every = evaluate_claim(study, _scalar(quantity="amplitude", value=0.5, unit="rad", atol=0.01))
    assert every.verdict is Verdict.FAIL and every.fraction_outside == pytest.approx(0.75)
    for claim in (_scalar(quantity="nope", value=1.0), _scalar(quantity="amplitude", value=1.0, where={"x.y": 1}),
                  _scalar(quantity="amplitude", value=1.0, where={"forcing.frequency": 9.0})):
        assert evaluate_claim(study, claim).verdict is Verdict.NOT_COMPARABLE


def test_qualitative_claims_use_the_software_classification(study):
    def verdict(quantity, expected, where):
        claim = QualitativeClaim(id="q", type="qualitative", source="thesis", quantity=quantity, expected=expected,
                                 where=where)
        return evaluate_claim(study, claim).verdict

    P, F, N = Verdict.PASS, Verdict.FAIL, Verdict.NOT_COMPARABLE
    w = "forcing.frequency"
    assert verdict("period", "period-2", {w: 2.0}) is P
    assert verdict("period", "period 1", {w: 2.0}) is F
    assert verdict("period", "periodic", {w: [1.0, 1.5, 2.0]}) is P
    assert verdict("period", "not periodic", {w: 2.5}) is P  # period 0: none found
    assert verdict("period", 2, {w: 2.0}) is P
    assert verdict("response", "period 2", {w: 2.0}) is P  # a string column, read by meaning
    assert verdict("response", "chaos", {w: 2.5}) is P  # "not periodic", and the row's chaotic is True
    assert verdict("response", "chaos", {w: 2.0}) is F  # "period-2"
    assert verdict("chaotic", "chaos", {w: 2.5}) is P
    assert verdict("chaotic", "chaos", {w: 2.0}) is F
    assert verdict("chaotic", True, {w: 2.5}) is P
    assert verdict("jump_up_frequency", "jump", {w: 2.0}) is P  # a jump frequency exists
    assert verdict("jump_up_frequency", "jump", {w: 1.0}) is F  # NaN: no jump found
    assert verdict("jump_up_frequency", "no jump", {w: 1.0}) is P
    assert verdict("model.torque.law", "polynomial", {}) is P
    assert verdict("amplitude", "hardening", {}) is N  # a word against numbers that are no classification


def test_classification_of_a_cell_against_a_word():
    assert classify_against("chaotic", 0.03)[0] is Verdict.PASS  # a positive Lyapunov exponent
    assert classify_against("not chaotic", -0.2)[0] is Verdict.PASS
    assert classify_against("hardening", "Hardening")[0] is Verdict.PASS
    assert classify_against(True, None)[0] is Verdict.NOT_COMPARABLE
    # the software's words, with the row's search limit and Lyapunov verdict
    unconverged = {"chaotic": False, "lyapunov_converged": False}
    assert classify_against("chaos", "not periodic", unconverged)[0] is Verdict.NOT_COMPARABLE
    assert classify_against("chaos", "not periodic", {**unconverged, "lyapunov_converged": True})[0] is Verdict.FAIL
    assert classify_against("chaos", "chaotic", {})[0] is Verdict.PASS
    assert classify_against("period-8", "not periodic", {"max_period": 4})[0] is Verdict.NOT_COMPARABLE
    assert classify_against("period-8", "not periodic", {"max_period": 16})[0] is Verdict.FAIL
    assert classify_against("period-8", "period-8", {"max_period": 16})[0] is Verdict.PASS
    assert classify_against("hardening", True, column="fit.hardening")[0] is Verdict.PASS  # the word names the flag
    assert classify_against("not hardening", True, column="hardening")[0] is Verdict.FAIL
    assert classify_against("softening", True, column="hardening")[0] is Verdict.NOT_COMPARABLE  # no such reading


def test_ordering_trend_and_series_claims(study):
    order = OrderingClaim(id="o", type="ordering", source="s", greater="amplitude", smaller="amplitude_low")
    assert evaluate_claim(study, order).verdict is Verdict.PASS
    flipped = OrderingClaim(id="o", type="ordering", source="s", greater="amplitude_low", smaller="amplitude")
    r = evaluate_claim(study, flipped)
    assert r.verdict is Verdict.FAIL and r.fraction_outside == 1.0 and r.worst_deviation == pytest.approx(0.89)
    up = TrendClaim(id="t", type="trend", source="s", quantity="amplitude", along="forcing.frequency",
                    expected="increasing")
    assert evaluate_claim(study, up).verdict is Verdict.PASS
    down = up.model_copy(update={"expected": "decreasing"})
    assert evaluate_claim(study, down).verdict is Verdict.FAIL
    ties = TrendClaim(id="t", type="trend", source="s", quantity="amplitude", along="model.torque.law",
                      expected="increasing")
    assert evaluate_claim(study, ties).verdict is Verdict.NOT_COMPARABLE  # text has no order
    tied = ties.model_copy(update={"along": "period"})  # periods 1, 1, 2, 0: two cases at period 1
    r = evaluate_claim(study, tied)
    assert r.verdict is Verdict.NOT_COMPARABLE and "share a value" in r.reason


def test_series_claim_against_a_csv_in_other_units(study, tmp_path):
    ref_dir = tmp_path / "reference"
    ref_dir.mkdir()
    t = np.linspace(0, 20, 333)  # not the result's grid
    lines = ["# analytic 1.78 cos(2.5 t), in degrees", "time [s],theta [deg]"]
    lines += [f"{a:.9g},{math.degrees(1.78 * math.cos(2.5 * a)):.9g}" for a in t]
    (ref_dir / "curve.csv").write_text("\n".join(lines) + "\n")
    claim = SeriesClaim(id="s", type="series", source="s", file="curve.csv", x="time", y="theta",
                        xtol=0.05, atol=0.02, where={"forcing.frequency": 2.5})
    r = evaluate_claim(study, claim, ref_dir)
    assert r.verdict is Verdict.PASS and r.deviation_unit == "rad"
    wrong = evaluate_claim(study, claim.model_copy(update={"where": {"forcing.frequency": 2.0}}), ref_dir)
    assert wrong.verdict is Verdict.FAIL and wrong.fraction_outside > 0.3
    missing = evaluate_claim(study, claim.model_copy(update={"file": "nope.csv"}), ref_dir)
    assert missing.verdict is Verdict.NOT_COMPARABLE
