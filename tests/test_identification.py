"""Damping identification from free vibration (runner.analysis.identification; thesis Ch. 5.1)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from fmu_src.model import Gravity, PendulumJoint, PolynomialTorque
from runner.analysis.identification import identify_damping, nrmse_fit_percent, read_angle_record, simulate_free_vibration

# Thesis Table 3.1 pendulum with the Table 5.2 joint, B = 22 N*mm*s/rad, in SI.
I, B, A, Y = 748.199e-6, 22e-3, 6.6000619, 51.3427229
GRAVITY = Gravity("exact", 0.05138, 93.2e-3)
TIME = np.linspace(0.0, 0.5, 1001)  # ~7 periods; the response decays to ~1e-3 of theta0
THETA0, NOISE = 0.3, 1e-3  # rad; a large release so that y is identifiable


def _record(seed: int) -> tuple[np.ndarray, np.ndarray]:
    clean = simulate_free_vibration(PendulumJoint(I, B, PolynomialTorque(A, Y), GRAVITY), TIME, THETA0)
    return clean, clean + NOISE * np.random.default_rng(seed).standard_normal(TIME.size)


def test_recovers_b_a_y_within_own_confidence_intervals():
    clean, noisy = _record(seed=0)
    res = identify_damping(TIME, noisy, I, a=1.3 * A, y=0.5 * Y, gravity=GRAVITY, fit_stiffness=True, b0=0.01)
    assert res.success and res.names == ("B", "a", "y", "theta0")
    for name, true in (("B", B), ("a", A), ("y", Y), ("theta0", THETA0)):
        lo, hi = res.interval(name)
        assert lo < true < hi, name
        assert hi - lo < 0.05 * abs(true), name  # informative intervals, not merely wide ones
    assert res.residual_std == pytest.approx(NOISE, rel=0.1)
    # Fit percentage with white noise of known sigma: 100 (1 - sigma sqrt(n) / ||y - mean y||).
    expected = 100.0 * (1.0 - NOISE * np.sqrt(TIME.size) / np.linalg.norm(noisy - noisy.mean()))
    assert res.fit_percent == pytest.approx(expected, abs=0.2)


def test_damping_only_from_noise_free_record_is_exact():
    clean, _ = _record(seed=0)
    res = identify_damping(TIME, clean, I, a=A, y=Y, gravity=GRAVITY)
    assert res.names == ("B", "theta0")
    assert res.value("B") == pytest.approx(B, rel=1e-6)
    assert res.fit_percent == pytest.approx(100.0, abs=1e-4)


def test_nrmse_fit_percent_definition():
    y = np.sin(np.linspace(0, 10, 500)) + 0.3
    assert nrmse_fit_percent(y, y) == 100.0
    assert nrmse_fit_percent(y, np.full_like(y, y.mean())) == pytest.approx(0.0, abs=1e-12)
    assert nrmse_fit_percent(y, y + 0.5 * (y - y.mean())) == pytest.approx(50.0, rel=1e-12)


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_read_series_round_trip(tmp_path, suffix):
    frame = pd.DataFrame({"time": TIME[:50], "theta": np.cos(TIME[:50])})
    path = tmp_path / f"free{suffix}"
    frame.to_csv(path, index=False) if suffix == ".csv" else frame.to_parquet(path)
    t, th = read_angle_record(path)
    np.testing.assert_allclose(t, frame["time"], rtol=1e-15)
    np.testing.assert_allclose(th, frame["theta"], rtol=1e-15)


def test_read_series_names_missing_column(tmp_path):
    path = tmp_path / "bad.csv"
    pd.DataFrame({"t": [0.0], "theta": [0.0]}).to_csv(path, index=False)
    with pytest.raises(ValueError, match="time"):
        read_angle_record(path)


@pytest.mark.slow
def test_confidence_interval_coverage_monte_carlo():
    # 40 noise realisations: the 95 % interval of B should cover the truth in about 38
    # (binomial: P(coverage <= 33 of 40) < 1 %), and the spread of the estimates should
    # match the reported standard error.
    hits, estimates, errors = 0, [], []
    for seed in range(1, 41):
        _, noisy = _record(seed)
        res = identify_damping(TIME, noisy, I, a=A, y=Y, gravity=GRAVITY, fit_stiffness=True, b0=0.02)
        lo, hi = res.interval("B")
        hits += lo < B < hi
        estimates.append(res.value("B"))
        errors.append(res.standard_error[0])
    assert hits >= 34
    assert np.std(estimates, ddof=1) == pytest.approx(np.mean(errors), rel=0.3)


def _independent_record(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Data not made by the fit's forward model: the equation written out here, classic RK4 at 10 us
    (not DOP853, not the model core), and encoder-like noise (a dithered uniform quantiser),
    not Gaussian."""
    m, l, g = GRAVITY.mass, GRAVITY.length, GRAVITY.g

    def f(s):
        th, om = s
        return np.array([om, -(B * om + m * g * l * np.sin(th) + A * th + Y * th**3) / I])

    h, every = 1e-5, 50  # TIME step 5e-4 = 50 RK4 steps
    s, out = np.array([THETA0, 0.0]), [THETA0]
    for _ in range(TIME.size - 1):
        for _ in range(every):
            k1 = f(s)
            k2 = f(s + 0.5 * h * k1)
            k3 = f(s + 0.5 * h * k2)
            k4 = f(s + h * k3)
            s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(s[0])
    clean = np.array(out)
    rng = np.random.default_rng(seed)
    step = NOISE * np.sqrt(12.0)  # a quantiser whose uniform error has std NOISE
    noisy = step * np.round((clean + rng.uniform(-0.5, 0.5, clean.size) * step) / step)
    return clean, noisy


def test_recovers_b_from_an_independently_simulated_quantised_record():
    clean, noisy = _independent_record(seed=3)
    assert np.max(np.abs(clean - _record(0)[0])) < 1e-8  # the two integrators agree; the noise differs
    res = identify_damping(TIME, noisy, I, a=1.3 * A, y=0.5 * Y, gravity=GRAVITY, fit_stiffness=True, b0=0.01)
    assert res.success
    for name, true in (("B", B), ("a", A), ("y", Y)):
        lo, hi = res.interval(name)
        assert lo < true < hi, name
    assert res.value("B") == pytest.approx(B, rel=0.02)


@pytest.mark.parametrize("compiled", [True, False])
def test_free_vibration_matches_the_closed_form_linear_oscillator(compiled):
    """Linear joint, no gravity: theta = theta0 e^(-z w t) (cos wd t + z w / wd sin wd t), on both paths
    of the right-hand side (compiled lanes and Python floats), for one lane and a batch of three."""
    from fmu_src.model import compiled as kernels

    if compiled and not kernels.AVAILABLE:
        pytest.skip("numba not installed")
    damping = np.array([B, 2 * B, 0.5 * B])
    theta = simulate_free_vibration(PendulumJoint(I, damping, PolynomialTorque(A, 0.0)), TIME, THETA0,
                                    compiled=compiled)
    w = np.sqrt(A / I)
    zeta = damping[:, None] / (2 * np.sqrt(A * I))
    wd = w * np.sqrt(1 - zeta**2)
    exact = THETA0 * np.exp(-zeta * w * TIME) * (np.cos(wd * TIME) + zeta * w / wd * np.sin(wd * TIME))
    assert np.abs(theta - exact).max() < 1e-9 * THETA0
    one = simulate_free_vibration(PendulumJoint(I, B, PolynomialTorque(A, 0.0)), TIME, THETA0, compiled=compiled)
    assert one.shape == TIME.shape and np.abs(one - exact[0]).max() < 1e-9 * THETA0


def test_compiled_and_float_right_hand_sides_give_the_same_identification():
    """The compiled lanes multiply by 1/inertia where the model divides: rounding, so the fitted B and
    release angle agree far inside the solver tolerance (rtol 1e-11 on the trajectory)."""
    from unittest import mock

    from fmu_src.model import compiled as kernels
    from runner.analysis import identification

    if not kernels.AVAILABLE:
        pytest.skip("numba not installed")
    time, meas = TIME[:400], _record(3)[1][:400]
    fast = identify_damping(time, meas, I, A, Y, GRAVITY)
    plain = simulate_free_vibration
    with mock.patch.object(identification, "simulate_free_vibration",
                           lambda *a, **k: plain(*a, compiled=False, **k)):
        slow = identify_damping(time, meas, I, A, Y, GRAVITY)
    np.testing.assert_allclose(fast.estimate, slow.estimate, rtol=1e-9)
    np.testing.assert_allclose(fast.simulated, slow.simulated, rtol=0, atol=1e-11 * THETA0)
