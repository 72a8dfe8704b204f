"""The one-term curve's cubics solved together (``hbm._roots_of_cubics``): the same numbers as one
``np.roots`` per frequency (the path it replaced), and amplitudes that solve the balance."""

from __future__ import annotations

import numpy as np
import pytest

from runner.analysis import hbm


def _one_at_a_time(co: hbm.DuffingCoefficients, omegas: np.ndarray) -> np.ndarray:
    amp = np.full((omegas.size, 3), np.nan)
    for i, w in enumerate(omegas):
        coeffs = hbm._cubic_in_u(co, float(w) ** 2, co.T0**2)
        roots = np.sqrt(hbm._positive_real_roots(coeffs, np.roots(np.trim_zeros(coeffs, "f"))))
        amp[i, :roots.size] = roots[:3]
    return amp


@pytest.mark.parametrize("seed", range(6))
def test_curve_equals_one_root_finding_per_frequency_and_solves_the_balance(seed):
    rng = np.random.default_rng(seed)
    co = hbm.DuffingCoefficients(c=rng.uniform(0.2, 3.0), h=rng.choice([-1.0, 1.0]) * rng.uniform(0.05, 2.0),
                                 B0=rng.uniform(0.0, 0.4), T0=rng.uniform(0.01, 1.0))
    omegas = np.linspace(0.05, 3.0, 400)
    curve = hbm.frequency_response(co, omegas)
    np.testing.assert_array_equal(curve.amplitude, _one_at_a_time(co, omegas))
    u, s = curve.amplitude**2, (omegas**2)[:, None]
    k, p = 0.75 * co.h, co.c - s
    balance = u * (p + k * u) ** 2 + co.B0**2 * s * u - co.T0**2  # G(u, s) of the module, written out
    finite = np.isfinite(u)
    assert finite[:, 0].all()  # a driven Duffing balance has a positive root at every frequency
    assert np.max(np.abs(balance[finite])) < 1e-9 * max(1.0, co.T0**2)


@pytest.mark.parametrize("co", [hbm.DuffingCoefficients(c=1.0, h=0.0, B0=0.1, T0=0.3),  # linear: leading zeros
                                hbm.DuffingCoefficients(c=1.0, h=0.5, B0=0.1, T0=0.0)])  # unforced: a zero root
def test_cubics_that_np_roots_trims_take_its_path(co):
    omegas = np.linspace(0.1, 2.0, 50)
    np.testing.assert_array_equal(hbm.frequency_response(co, omegas).amplitude, _one_at_a_time(co, omegas))
    if co.h == 0.0:  # closed form of the linear oscillator
        exact = co.T0 / np.sqrt((co.c - omegas**2) ** 2 + (co.B0 * omegas) ** 2)
        np.testing.assert_allclose(hbm.frequency_response(co, omegas).amplitude[:, 0], exact, rtol=1e-12)
