"""Period and chaos classification of forced responses (runner.analysis.classify, lyapunov) on known cases.

References, all independent of this code:
- linear: x'' + 0.2 x' + 2 x = 0.3 cos 1.3 t, the steady state is the analytic period-1
  response and both Lyapunov exponents are -B/2 = -0.1 (underdamped, the flow contracts
  areas by exp(-B t) and rotates);
- double-well Duffing x'' + 0.3 x' - x + x^3 = g cos 1.2 t (Guckenheimer & Holmes 1983,
  Sec. 2.2; the classic period-doubling sequence): g = 0.28 period 2, g = 0.29 period 4,
  from (1, 0);
- Ueda (1979): x'' + 0.05 x' + x^3 = 7.5 cos t is chaotic, largest exponent about 0.1 1/s
  (literature values 0.09-0.11).

Integration: RK4 with 128 steps per forcing period (h = 2 pi / (128 w)); its truncation
error on these orbits is checked against DOP853 at rtol = atol = 1e-12 below.
"""

from __future__ import annotations

import numpy as np
import pytest

from fmu_src.model import Harmonic, PendulumJoint, PolynomialTorque
from runner.analysis.classify import response_label, run_forced
from runner.analysis.forced.poincare import stroboscopic_period
from runner.analysis.forced.phase_integration import integrate_periods

SPP = 128
CASES = {  # name: (damping, a, y, forcing amplitude, frequency, initial state)
    "linear": (0.2, 2.0, 0.0, 0.3, 1.3, (0.0, 0.0)),
    "duffing_p2": (0.3, -1.0, 1.0, 0.28, 1.2, (1.0, 0.0)),
    "duffing_p4": (0.3, -1.0, 1.0, 0.29, 1.2, (1.0, 0.0)),
    "ueda": (0.05, 0.0, 1.0, 7.5, 1.0, (1.0, 0.0)),
}
NAMES = list(CASES)


def _joint(columns):
    b, a, y, amp, w = (np.array(c, dtype=float) for c in columns[:5])
    return PendulumJoint(1.0, b, PolynomialTorque(a, y), forcing=Harmonic(amp, w))


@pytest.fixture(scope="module")
def run():
    """All four cases advance as one batch: 100 transient periods, 33 classified, 600 for the exponent
    (Ueda needs them to converge)."""
    columns = list(zip(*CASES.values()))
    y0 = np.array(columns[5], dtype=float).T
    return run_forced(_joint(columns), y0, transient_periods=100, window_periods=33, steps_per_period=SPP,
                      max_period=16, rtol=1e-6, lyapunov_periods=600, sample_every=SPP)


def _lane(name):
    return NAMES.index(name)


def test_linear_case_is_period_one_with_exponent_minus_half_the_damping(run):
    k = _lane("linear")
    assert run.periods[k].period == 1
    assert run.periods[k].mismatch < 1e-10
    # the running estimate's error is bounded by log(condition of the rotation) / elapsed time ~ 1e-3
    assert run.lyapunov.exponent[k] == pytest.approx(-0.1, abs=2e-3)
    assert bool(run.lyapunov.converged[k]) and not bool(run.lyapunov.is_chaotic[k])
    # the stroboscopic point is the analytic steady state theta = A cos(wt - phi) at t = 2 pi n / w
    amp, lag = 0.3 / np.hypot(2.0 - 1.3**2, 0.2 * 1.3), np.arctan2(0.2 * 1.3, 2.0 - 1.3**2)
    np.testing.assert_allclose(run.strobe[-1, :, k], [amp * np.cos(lag), amp * 1.3 * np.sin(lag)], rtol=1e-6)


@pytest.mark.parametrize("name, period", [("duffing_p2", 2), ("duffing_p4", 4)])
def test_period_doubling_of_the_double_well_duffing(run, name, period):
    k = _lane(name)
    assert run.periods[k].period == period
    assert response_label(run.periods[k], run.lyapunov, (k,)) == f"period-{period}"
    assert run.lyapunov.exponent[k] < -0.01 and bool(run.lyapunov.converged[k])
    # the cycle is an orbit of the ODE, not of the RK4 map: DOP853 (1e-12) from its point closes it
    start = run.strobe[-1, :, k]
    b, a, y, amp, w, _ = CASES[name]
    joint = PendulumJoint(1.0, b, PolynomialTorque(a, y), forcing=Harmonic(amp, w))
    back = integrate_periods(joint, start, period, SPP, sample_every=SPP, method="dop853", rtol=1e-12,
                             atol=1e-12).y[-1]
    # RK4 at this step: ~h^4 = 3e-6 per period, amplified near a period doubling (multiplier near -1)
    assert np.linalg.norm(back - start) < 1e-5 * np.linalg.norm(start)


def test_ueda_oscillator_is_chaotic_with_a_converged_positive_exponent(run):
    k = _lane("ueda")
    assert run.periods[k].period is None and run.periods[k].mismatch > 1e-2
    assert bool(run.lyapunov.converged[k]) and bool(run.lyapunov.is_chaotic[k])
    assert 0.07 < run.lyapunov.exponent[k] < 0.13
    assert response_label(run.periods[k], run.lyapunov, (k,)) == "chaotic"


def test_detected_transient_is_within_the_stated_one(run):
    for name in ("linear", "duffing_p2", "duffing_p4"):
        assert run.settled_at[_lane(name)] is not None and run.settled_at[_lane(name)] < 100
    assert run.settled_at[_lane("ueda")] is None


def test_stroboscopic_period_of_synthetic_points():
    cycle = np.array([[1.0, 0.0], [0.5, 0.2], [-0.3, 0.1]])
    points = np.tile(cycle, (12, 1)) + 1e-9
    res = stroboscopic_period(points, scale=1.0, max_period=8, rtol=1e-6)
    assert res.period == 3 and res.label == "period-3"
    noisy = points + np.random.default_rng(1).normal(scale=1e-3, size=points.shape)
    assert stroboscopic_period(noisy, 1.0, 8, 1e-6).period is None
    with pytest.raises(ValueError, match="at least 17"):
        stroboscopic_period(points[:10], 1.0, 8)
