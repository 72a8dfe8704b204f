"""Periods and extremes read between samples, against closed forms (free vibration, SEA overshoot)."""

from __future__ import annotations

import numpy as np
import pytest

from fmu_src.model import PendulumJoint, PolynomialTorque
from runner.analysis.sampled import hermite_crossings, refined_extreme
from runner.kinds import get_kind
from runner.kinds.free_vibration import static_equilibrium

I, B, K = 0.8, 0.05, 3.0  # a lightly damped linear oscillator


def _damped(t, theta0=0.3, omega0=-0.2):
    """Closed form of I x'' + B x' + K x = 0 and its derivative; w_d."""
    wn, zeta = np.sqrt(K / I), B / (2 * np.sqrt(K * I))
    wd, decay = wn * np.sqrt(1 - zeta**2), zeta * wn
    c2 = (omega0 + decay * theta0) / wd
    e = np.exp(-decay * t)
    x = e * (theta0 * np.cos(wd * t) + c2 * np.sin(wd * t))
    v = -decay * x + e * wd * (-theta0 * np.sin(wd * t) + c2 * np.cos(wd * t))
    return x, v, wd


def test_free_vibration_period_of_a_decaying_linear_record_is_2pi_over_wd():
    study = get_kind("free_vibration").Study.model_validate({
        "name": "lin", "kind": "free_vibration",
        "model": {"inertia": I, "damping": B, "torque": {"law": "polynomial", "a": K, "y": 0.0}},
        "initial": {"theta": 0.3, "omega": -0.2},
        "simulation": {"t_end": 60.0, "dt": 0.05, "method": "dop853", "rtol": 1e-12, "atol": 1e-14}})
    result = get_kind("free_vibration").run_case(study)
    wd = _damped(np.zeros(1))[2]
    assert result.scalars["theta_equilibrium"] == 0.0
    assert abs(result.scalars["period_mean"] / (2 * np.pi / wd) - 1) < 1e-6


def test_hermite_crossings_of_the_closed_form_at_a_coarse_output():
    t = np.arange(0.0, 40.0, 0.1)  # ~37 samples per period
    x, v, wd = _damped(t)
    tc = hermite_crossings(t, x, v)
    # exact upward zeros: x = R e^{-dt} cos(wd t - phi) crosses 0 upwards where wd t - phi = -pi/2 + 2 pi n
    phi = np.arctan2((-0.2 + B / (2 * I) * 0.3) / wd, 0.3)
    exact = (phi - np.pi / 2 + 2 * np.pi * np.arange(0, 30)) / wd
    exact = exact[(exact > t[0]) & (exact < t[-1])]
    assert tc.size == exact.size
    assert np.max(np.abs(tc - exact)) < 1e-5 * (2 * np.pi / wd)


def test_static_equilibrium_is_the_well_the_record_sits_in():
    double_well = PendulumJoint(1.0, 0.1, PolynomialTorque(-1.0, 1.0))  # wells at +-1
    theta = 1.0 + 0.2 * np.cos(np.linspace(0, 30, 500)) * np.exp(-np.linspace(0, 3, 500))
    assert static_equilibrium(double_well, theta) == pytest.approx(1.0, abs=1e-12)
    assert static_equilibrium(double_well, -theta) == pytest.approx(-1.0, abs=1e-12)


@pytest.mark.parametrize("dt", [0.002, 0.05])
def test_sampled_peak_refined_to_the_analytic_peak(dt):
    """The first overshoot of x(0) = 0, x'(0) = 1: its exact peak from x'(t*) = 0 in closed form."""
    t = np.arange(0.0, 5.0, dt) + 0.37 * dt  # samples not on the peak
    x, v, wd = _damped(t, 0.0, 1.0)
    decay = B / (2 * I)
    t_peak = np.arctan(wd / decay) / wd
    x_peak = np.exp(-decay * t_peak) * np.sin(wd * t_peak) / wd
    value, when = refined_extreme(t, x, v)
    assert abs(value - x_peak) < 1e-5 * x_peak
    assert abs(when - t_peak) < 1e-3
    sample_error = x_peak - x.max()
    assert abs(value - x_peak) < 0.01 * sample_error  # the refinement is what closes the gap
    low, _ = refined_extreme(t, -x, -v, largest=False)
    assert low == pytest.approx(-value, rel=1e-14)
