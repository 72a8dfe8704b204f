"""Shooting, Floquet and Lyapunov on the compiled tangent kernels against the numpy variational RK4.

The analysis layer (runner.analysis.forced.shooting, runner.analysis.lyapunov) takes the
compiled kernels wherever they cover the joint; ``kernels=False`` keeps the numpy variational
RK4 it used before. Both implement one RK4 map and its exact Jacobian, so Newton lands on the
same fixed point and the multipliers and exponents agree to rounding: checked here on the
thesis's Ch. 4 tau1 joint (the frequency-response and bifurcation cases), a cable joint with
gravity, and an escaping lane.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("numba")

from fmu_src.model import CableTorque, Gravity, Harmonic, PendulumJoint, PolynomialTorque  # noqa: E402
from fmu_src.model import compiled_tangent as ct  # noqa: E402
from runner.analysis.classify import run_forced  # noqa: E402
from runner.analysis.forced.phase_integration import use_kernels  # noqa: E402
from runner.analysis.forced.shooting import shoot_orbit  # noqa: E402
from runner.analysis.lyapunov import floquet_exponent, largest_lyapunov  # noqa: E402
from runner.backends.base import CaseTimeout, time_limit  # noqa: E402


def tau1(amplitude, frequency) -> PendulumJoint:
    """Thesis Ch. 4 tau1, normalised Eq. 4.1, gravity ignored (studies/thesis/ch4_fig4_3_frequency_response.yaml)."""
    return PendulumJoint(1.0, 0.0295, PolynomialTorque(1.8356288902, 2.5743876963),
                         forcing=Harmonic(amplitude, frequency))


def both_shots(joint, state, omega, spp, scale):
    return [shoot_orbit(joint, state, omega, spp, 1e-13, scale, max_iter=12, kernels=k) for k in (True, False)]


def test_shooting_fixed_points_and_multipliers_agree_with_numpy_on_the_thesis_sweep():
    # the Fig. 4.3 joint at T0 = 0.5 across its resonance, from a coarse settle (lanes close to their orbits)
    w = np.array([0.8, 1.2, 1.4, 1.6, 2.0])
    joint = tau1(0.5, w)
    start = ct.stroboscopic(joint, np.array([0.3, 0.0]), 60, 48).state
    scale = np.linalg.norm(start, axis=0)
    (p_c, conv_c, mu_c), (p_n, conv_n, mu_n) = both_shots(joint, start, w, 48, scale)
    assert np.all(conv_c) and np.all(conv_n)
    np.testing.assert_allclose(p_c, p_n, rtol=0, atol=1e-10 * np.max(np.abs(p_n)))
    np.testing.assert_allclose(mu_c, mu_n, rtol=1e-10)
    # and it is the orbit: one more period of the state alone returns to it
    np.testing.assert_allclose(ct.stroboscopic(joint, p_c, 1, 48).state, p_c, rtol=0, atol=1e-11)


def test_shooting_agrees_on_a_cable_joint_with_gravity():
    joint = PendulumJoint(0.01, 0.002, CableTorque(3, 700.0, 20.0), Gravity("exact", 0.05, 0.2),
                          Harmonic(0.02, np.array([1.2, 3.0])))
    start = ct.stroboscopic(joint, np.array([0.05, 0.0]), 30, 1024).state
    scale = np.linalg.norm(start, axis=0)
    (p_c, conv_c, mu_c), (p_n, conv_n, mu_n) = both_shots(joint, start, np.array([1.2, 3.0]), 1024, scale)
    assert np.all(conv_c) and np.all(conv_n)
    np.testing.assert_allclose(p_c, p_n, rtol=0, atol=1e-10 * np.max(np.abs(p_n)))
    # the numpy cable stiffness is a complex-step slope (~1e-10 relative), which the period amplifies
    np.testing.assert_allclose(mu_c, mu_n, rtol=1e-8)


def test_an_escaping_lane_does_not_stop_the_others():
    joint = PendulumJoint(1.0, 0.1, PolynomialTorque(1.0, np.array([1.0, -5.0])), forcing=Harmonic(20.0, 1.0))
    with np.errstate(all="ignore"):
        p, conv, mu = shoot_orbit(joint, np.array([[0.1, 0.1], [0.0, 0.0]]), np.array(1.0), 64, 1e-10,
                                  np.ones(2), kernels=True)
    assert not conv[1] and mu[1] == np.inf
    assert np.all(np.isfinite(p[:, 0]))


def test_floquet_exponents_in_run_forced_equal_the_numpy_ones():
    # Fig. 4.11's period-1 orbits (T0 = 5.5) and the Ch. 4 bifurcation case T0 = 9, w = 1.5: run_forced (as the
    # period classifier calls it, kernels by default) against the numpy monodromy from the same window end
    joint = tau1(np.array([5.5, 5.5, 9.0]), np.array([2.1, 1.85, 1.5]))
    run = run_forced(joint, np.array([1.8, 0.0]), transient_periods=300, window_periods=33, steps_per_period=128,
                     lyapunov_periods=100)
    assert run.lyapunov_method == "floquet"
    found = np.array([r.period for r in run.periods])
    want = floquet_exponent(joint, run.window.y[-1], found, 128, kernels=False)
    np.testing.assert_allclose(run.lyapunov.exponent, want.exponent, rtol=1e-10)
    assert np.all(run.lyapunov.exponent < 0)


def test_largest_lyapunov_equals_the_numpy_run_on_a_periodic_thesis_case():
    # T0 = 9, w = 1.5 settles on a periodic orbit: the running estimate converges and is not chaos-sensitive
    joint = tau1(9.0, 1.5)
    y0 = ct.stroboscopic(joint, np.array([1.8, 0.0]), 200, 128).state
    got = largest_lyapunov(joint, y0, transient_periods=10, periods=60, steps_per_period=128, kernels=True)
    want = largest_lyapunov(joint, y0, transient_periods=10, periods=60, steps_per_period=128, kernels=False)
    np.testing.assert_allclose(got.running, want.running, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(got.final_state, want.final_state, rtol=0, atol=1e-10)
    assert got.converged == want.converged


def test_the_kernels_honour_the_case_time_limit_and_refuse_what_they_do_not_cover():
    joint = tau1(5.5, 1.5)
    with time_limit(0.0), pytest.raises(CaseTimeout):
        shoot_orbit(joint, np.array([0.5, 0.0]), np.asarray(1.5), 64, 1e-10, np.asarray(1.0), kernels=True)
    with time_limit(0.0), pytest.raises(CaseTimeout):
        largest_lyapunov(joint, np.array([0.5, 0.0]), transient_periods=0, periods=10, kernels=True)

    class Other(PolynomialTorque):
        pass

    other = PendulumJoint(1.0, 0.1, Other(1.0, 1.0), forcing=Harmonic(1.0, 1.0))
    assert use_kernels(joint) and not use_kernels(other) and not use_kernels(joint, False)
    with pytest.raises(ValueError, match="no compiled tangent kernel"):
        use_kernels(other, True)
