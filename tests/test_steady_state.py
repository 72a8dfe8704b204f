"""Steady-state measures, batched integration and frequency sweeps (runner.analysis.forced)."""

from dataclasses import replace

import numpy as np
import pytest

from fmu_src.model import Harmonic, PendulumJoint, PolynomialTorque
from runner.analysis import mhbm
from runner.analysis.forced.measures import half_peak_to_peak, steady_state
from runner.analysis.forced.phase_integration import integrate_periods
from runner.analysis.forced.sweep import frequency_sweep

LINEAR = PendulumJoint(inertia=1.0, damping=0.2, torque=PolynomialTorque(2.0, 0.0), forcing=Harmonic(0.3, 1.3))


def _linear_response(joint):
    k, b, t0, w = joint.torque.a, joint.damping, joint.forcing.amplitude, joint.forcing.frequency
    return t0 / np.hypot(k - w**2, b * w), np.arctan2(b * w, k - w**2)


def test_measures_of_an_analytic_signal_are_exact():
    w, spp = 2.0, 64
    t = np.arange(0, 30 * spp + 1) * (2 * np.pi / w) / spp
    x = 0.1 + 0.7 * np.cos(w * t - 0.4) + 0.05 * np.cos(3 * w * t)
    xd = -0.7 * w * np.sin(w * t - 0.4) - 0.15 * w * np.sin(3 * w * t)
    m = steady_state(t, x, xd, 2 * np.pi / w, transient=0.0)
    assert m.first_harmonic == pytest.approx(0.7, rel=1e-12)
    assert m.phase == pytest.approx(0.4, abs=1e-12)
    assert m.mean == pytest.approx(0.1, abs=1e-12)
    fine = np.linspace(0, 2 * np.pi, 200001)
    exact = 0.5 * np.ptp(0.7 * np.cos(fine - 0.4) + 0.05 * np.cos(3 * fine))
    raw = 0.5 * np.ptp(x[: spp + 1])
    # parabolic refinement: >10x closer than the raw samples, 1e-4 at 64 samples/period
    assert abs(m.amplitude / exact - 1) < 1e-4 < abs(raw / exact - 1) / 10
    assert half_peak_to_peak(x[: spp + 1]) == pytest.approx(m.amplitude, rel=1e-12)
    with pytest.raises(ValueError, match="integer number of samples"):
        steady_state(t, x, xd, 2 * np.pi / w * 1.001, transient=0.0)


@pytest.mark.parametrize("method, rel", [("rk4", 1e-5), ("dop853", 1e-8)])
def test_linear_forced_oscillator_from_rest_settles_to_the_analytic_response(method, rel):
    # rel: RK4 at 128 steps/period has a relative error ~ (w_n h)^4 ~ 1e-6; DOP853 at rtol 1e-12
    amp, lag = _linear_response(LINEAR)
    spp = 128
    traj = integrate_periods(LINEAR, np.zeros(2), 80, spp, method=method, rtol=1e-12, atol=1e-13)
    m = steady_state(traj.t, traj.y[:, 0], traj.y[:, 1], 2 * np.pi / LINEAR.forcing.frequency, settle_tol=1e-9)
    assert m.settled
    # the homogeneous part decays as exp(-B t / 2): 1e-9 of the size is reached after ~ln(1e9)/(B T / 2) periods
    expected_skip = np.log(1e9) / (0.5 * LINEAR.damping * 2 * np.pi / LINEAR.forcing.frequency)
    assert 0.5 * expected_skip < m.transient_periods < 1.5 * expected_skip
    assert m.first_harmonic == pytest.approx(amp, rel=rel)
    assert m.phase == pytest.approx(lag, abs=rel)
    assert m.amplitude == pytest.approx(amp, rel=max(rel, 1e-6))


def test_rk4_stroboscopic_error_converges_at_fourth_order():
    joint = PendulumJoint(inertia=1.0, damping=0.1, torque=PolynomialTorque(1.0, 1.0), forcing=Harmonic(0.5, 1.2))
    ref = integrate_periods(joint, np.array([0.5, 0.0]), 5, 64, sample_every=64, method="dop853",
                            rtol=1e-13, atol=1e-14).y[-1]
    errors = [np.linalg.norm(integrate_periods(joint, np.array([0.5, 0.0]), 5, n, sample_every=n).y[-1] - ref)
              for n in (64, 128, 256)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((orders > 3.6) & (orders < 4.4))


def test_a_batch_of_frequencies_steps_like_each_case_alone():
    omegas = np.array([0.9, 1.3, 2.1])
    batch = replace(LINEAR, forcing=replace(LINEAR.forcing, frequency=omegas))
    together = integrate_periods(batch, np.array([0.1, 0.0]), 3, 64).y[-1]
    for j, w in enumerate(omegas):
        alone = integrate_periods(replace(LINEAR, forcing=replace(LINEAR.forcing, frequency=w)), np.array([0.1, 0.0]),
                                  3, 64).y[-1]
        np.testing.assert_allclose(together[:, j], alone, rtol=1e-13, atol=1e-15)


def test_sweeps_jump_within_one_frequency_step_of_the_balance_folds():
    # lightly damped hardening Duffing: zeta = 0.02, folds at w = 1.175 (jump-up) and 1.693 (jump-down)
    joint = PendulumJoint(inertia=1.0, damping=0.04, torque=PolynomialTorque(1.0, 0.5), forcing=Harmonic(0.15, 1.0))
    folds = sorted(f.omega for f in mhbm.continue_branch(joint, 0.6, 2.2, harmonics=5, stability=False).folds)
    assert len(folds) == 2
    step = 0.02
    omegas = np.arange(0.8, 1.8 + 1e-9, step)
    sweep = frequency_sweep(joint, omegas, settle_periods=40, measure_periods=4, steps_per_period=64,
                            initial_settle_periods=200)
    up = np.argmax(np.abs(np.diff(sweep.up.amplitude)))  # the jump down, between omegas[up] and omegas[up+1]
    down = np.argmax(np.abs(np.diff(sweep.down.amplitude)))
    assert sweep.up.amplitude[up] > 3 * sweep.up.amplitude[up + 1]
    assert sweep.down.amplitude[down] > 1.5 * sweep.down.amplitude[down + 1]
    assert omegas[up] - step <= folds[1] <= omegas[up + 1] + step
    assert omegas[down] - step <= folds[0] <= omegas[down + 1] + step
    # outside the fold interval both directions find the same single response (skipping the two
    # frequencies after the jump down, where 40 periods leave ~5 % of the jump's transient)
    single = (omegas < folds[0] - step) | (omegas > folds[1] + 3 * step)
    np.testing.assert_allclose(sweep.up.amplitude[single], sweep.down.amplitude[single], rtol=2e-2)


def test_several_sweeps_advance_as_one_batch():
    omegas = np.array([1.0, 1.2, 1.4])
    dampings = np.array([0.1, 0.3])
    batch = replace(LINEAR, damping=dampings)
    both = frequency_sweep(batch, omegas, settle_periods=5, measure_periods=2, steps_per_period=32)
    for j, b in enumerate(dampings):
        one = frequency_sweep(replace(LINEAR, damping=float(b)), omegas, settle_periods=5, measure_periods=2,
                              steps_per_period=32)
        np.testing.assert_allclose(both.up.amplitude[:, j], one.up.amplitude, rtol=1e-12)
        np.testing.assert_allclose(both.down.amplitude[:, j], one.down.amplitude, rtol=1e-12)


@pytest.mark.parametrize("shoot", [False, True])
def test_adaptive_settling_gives_each_case_of_a_batch_what_it_gets_alone(shoot):
    # dampings 0.05 .. 0.4 settle after very different numbers of periods; a lane that has settled is
    # frozen while the others go on, so its sweep is bit-for-bit the one it gets alone (any batch, any
    # number of workers, resumed or not)
    omegas = np.array([1.0, 1.3, 1.6, 1.9])
    dampings = np.array([0.05, 0.4, 0.15])
    joint = replace(LINEAR, torque=PolynomialTorque(2.0, 0.8))
    kw = dict(settle_periods=90, measure_periods=2, steps_per_period=32, settle_tol=1e-4, check_every=3,
              shoot=shoot)
    both = frequency_sweep(replace(joint, damping=dampings), omegas, **kw)
    assert len(set(both.settle_periods[1:, 0].sum(axis=0))) == 3  # the lanes did need different periods
    for j, b in enumerate(dampings):
        one = frequency_sweep(replace(joint, damping=float(b)), omegas, **kw)
        for d in ("up", "down"):
            np.testing.assert_array_equal(getattr(both, d).amplitude[:, j], getattr(one, d).amplitude)
            np.testing.assert_array_equal(getattr(both, d).residual[:, j], getattr(one, d).residual)
        np.testing.assert_array_equal(both.settle_periods[..., j], one.settle_periods)


def test_shooting_finds_the_analytic_orbit_and_its_floquet_multiplier():
    from runner.analysis.forced.shooting import shoot_orbit

    amp, lag = _linear_response(LINEAR)
    w = LINEAR.forcing.frequency
    exact = np.array([amp * np.cos(lag), amp * w * np.sin(lag)])  # theta, theta' at t = 2 pi n / w
    orbit, converged, mult = shoot_orbit(LINEAR, np.array([0.5, -0.3]), np.asarray(w), 256, 1e-12, np.asarray(amp))
    assert converged
    # the map of a linear ODE is affine: Newton lands in one step, on the RK4 map's fixed point (~(w_n h)^4 off)
    np.testing.assert_allclose(orbit, exact, rtol=1e-6)
    # complex multipliers of a damped linear oscillator: |mu| = exp(-B T / 2)
    assert mult == pytest.approx(np.exp(-0.5 * LINEAR.damping * 2 * np.pi / w), rel=1e-8)


@pytest.mark.slow  # ~20 s: the plain, lightly damped sweep is the expensive reference
def test_shooting_sweep_matches_plain_integration():
    # the same hardening case as the jump test, coarser: shooting only shortens transients
    joint = PendulumJoint(inertia=1.0, damping=0.04, torque=PolynomialTorque(1.0, 0.5), forcing=Harmonic(0.15, 1.0))
    omegas = np.arange(1.0, 1.8 + 1e-9, 0.2)
    kw = dict(settle_periods=150, measure_periods=3, steps_per_period=48, initial_settle_periods=200, settle_tol=5e-3)
    plain = frequency_sweep(joint, omegas, **kw)
    shot = frequency_sweep(joint, omegas, shoot=True, **kw)
    # both settle to 5e-3 of the amplitude: the two agree to a few times that, on both branches
    assert np.ptp(plain.up.amplitude[:-1]) > 1.0 and plain.up.amplitude[-1] < 0.2  # the up sweep jumps down
    np.testing.assert_allclose(shot.up.amplitude, plain.up.amplitude, rtol=2e-2)
    np.testing.assert_allclose(shot.down.amplitude, plain.down.amplitude, rtol=2e-2)
    assert shot.settle_periods.sum() < plain.settle_periods.sum()


@pytest.mark.slow  # ~15 s: the thesis's strongly nonlinear tau1 (3/4 h A^2 up to 16 c)
def test_predictor_keeps_a_strongly_hardening_upper_branch_to_its_fold():
    # Ch. 4 tau1, normalised, T0 = 0.3: multi-harmonic folds at 1.700 and 3.896 rad/s. Without the secant
    # predictor a 0.25 rad/s step knocks the state off the upper branch ~0.7 rad/s before its fold.
    joint = PendulumJoint(1.0, 0.0295, PolynomialTorque(1.8356288902, 2.5743876963), forcing=Harmonic(0.3, 1.0))
    folds = sorted(f.omega for f in mhbm.continue_branch(joint, 0.6, 5.0, harmonics=7, stability=False).folds)
    step = 0.25
    omegas = np.arange(0.6, 5.0 + 1e-9, step)
    sweep = frequency_sweep(joint, omegas, 150, 3, 48, initial_settle_periods=300, settle_tol=0.01, check_every=3,
                            shoot=True, predictor=True)
    up = np.argmax(-np.diff(sweep.up.amplitude))  # the up sweep falls between omegas[up] and omegas[up + 1]
    down = np.argmax(-np.diff(sweep.down.amplitude))
    assert omegas[up] - step <= folds[1] <= omegas[up + 1] + step
    assert omegas[down] - step <= folds[0] <= omegas[down + 1] + step
