"""Multi-harmonic balance (runner.analysis.mhbm) against the one-term closed form, Floquet theory and DOP853."""

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from fmu_src.model import CableTorque, Harmonic, PendulumJoint, PolynomialTorque, rk4_step
from runner.analysis import hbm, mhbm
from fmu_src.model import restoring, tangent_stiffness
from runner.analysis.forced.measures import half_peak_to_peak, measure_trajectory
from runner.analysis.forced.phase_integration import integrate_periods

I_THESIS = 748.199
HARD = PendulumJoint(inertia=1.0, damping=0.0295, torque=PolynomialTorque(1373.4157 / I_THESIS, 1926.1543 / I_THESIS),
                     forcing=Harmonic(0.6699, 1.0))
SOFT = PendulumJoint(inertia=1.0, damping=0.0295, torque=PolynomialTorque(8378.0031 / I_THESIS, -510.1081 / I_THESIS),
                     forcing=Harmonic(0.6699, 1.0))
SOFT_BARRIER = np.sqrt(SOFT.torque.a / -SOFT.torque.y)  # potential maximum of the softening well, 4.05 rad


@pytest.mark.parametrize("joint, w0, w1, kwargs", [
    (HARD, 0.5, 7.0, {}),
    (HARD, 7.0, 0.5, {}),
    (SOFT, 4.5, 2.0, {"max_amplitude": 0.9 * SOFT_BARRIER}),
    (SOFT, 2.0, 4.5, {"max_amplitude": 0.9 * SOFT_BARRIER}),
], ids=["hard-up", "hard-down", "soft-down", "soft-up"])
def test_one_harmonic_continuation_reproduces_the_closed_form(joint, w0, w1, kwargs):
    co = hbm.duffing_coefficients(joint)
    branch = mhbm.continue_branch(joint, w0, w1, harmonics=1, **kwargs)
    for w, a in zip(branch.omega, branch.first_harmonic):
        assert np.min(np.abs(hbm.amplitudes(co, w) - a)) <= 1e-9 * a
    np.testing.assert_allclose(branch.coefficients[:, 0], 0.0, atol=1e-12)  # symmetric: no mean
    exact = hbm.fold_points(co)
    found = sorted(f.omega for f in branch.folds)
    if joint is HARD:
        assert found == pytest.approx([f.omega for f in exact], rel=1e-6, abs=0)
        est = hbm.brennan_jump_frequencies(co)  # zeta = 0.0109 here: inside the 1 % band of test_hbm
        assert found[0] == pytest.approx(est.jump_up, rel=0.01)
        assert found[1] == pytest.approx(est.jump_down, rel=0.01)
    elif w1 > w0:
        # inside the well the softening curve has only the jump-up fold of the lower branch
        assert found == pytest.approx([exact[0].omega], rel=1e-6, abs=0)
    else:
        # sweeping down, the resonant branch grows towards the barrier without a fold (escape)
        assert found == [] and branch.stopped == "amplitude above max_amplitude"


def test_fold_refinement_reaches_rounding_accuracy():
    co = hbm.duffing_coefficients(HARD)
    branch = mhbm.continue_branch(HARD, 0.5, 7.0, harmonics=1)
    for got, ref in zip(sorted(f.omega for f in branch.folds), [f.omega for f in hbm.fold_points(co)]):
        assert abs(got - ref) <= 1e-10 * ref


def test_one_harmonic_stability_matches_the_slow_flow_away_from_folds():
    # weakly nonlinear (h A^2 / c < 0.3 on the whole curve), where the one-term orbit is close
    # to the true one; Floquet about it and the slow flow then agree except within 0.5 % of a fold
    joint = PendulumJoint(inertia=1.0, damping=0.02, torque=PolynomialTorque(1.0, 0.05), forcing=Harmonic(0.05, 1.0))
    co = hbm.duffing_coefficients(joint)
    branch = mhbm.continue_branch(joint, 0.8, 1.5, harmonics=1)
    folds = np.array([f.omega for f in hbm.fold_points(co)])
    away = np.min(np.abs(branch.omega[:, None] - folds[None]), axis=1) > 0.005 * folds.max()
    slow = hbm._dG_du(co, branch.first_harmonic**2, branch.omega**2) > 0
    assert np.array_equal(branch.stable[away], slow[away])
    assert np.any(~branch.stable[away])  # the middle branch is found and flagged


@pytest.mark.parametrize("joint, w0, w1, kwargs", [
    (HARD, 0.8, 7.0, {"max_amplitude": 10.0}),
    (SOFT, 2.0, 4.5, {"max_amplitude": 0.9 * SOFT_BARRIER}),
], ids=["hardening", "softening"])
def test_stability_changes_exactly_at_the_folds_with_seven_harmonics(joint, w0, w1, kwargs):
    # a saddle-node: one Floquet multiplier crosses +1 where the branch turns, nowhere else
    branch = mhbm.continue_branch(joint, w0, w1, harmonics=7, **kwargs)
    changes = np.nonzero(np.diff(branch.stable.astype(int)))[0]
    assert len(changes) == len(branch.folds) >= 1
    # H = 7 is not exact for these strongly nonlinear cases (h A^2 / c up to 22), so the
    # Floquet crossing may sit one continuation step from the balance's fold: 1e-3 relative
    for i, fold in zip(changes, branch.folds):
        assert abs(0.5 * (branch.omega[i] + branch.omega[i + 1]) / fold.omega - 1) < 1e-3
    # the branch starts stable (resonant branch of tau1, lower branch of tau3); the segment after
    # the first fold, the middle branch, is unstable; for tau1 the lower branch after the second is stable
    assert np.all(branch.stable[: changes[0] + 1])
    assert not np.any(branch.stable[changes[0] + 1: (changes[1] + 1) if len(changes) > 1 else None])
    if len(changes) > 1:
        assert np.all(branch.stable[changes[1] + 1:])
        middle = slice(changes[0] + 1, changes[1] + 1)
        assert np.all((branch.omega[middle] > branch.folds[1].omega) & (branch.omega[middle] < branch.folds[0].omega))


def test_floquet_multipliers_of_the_linear_oscillator_are_exact():
    b0, k, w = 0.1, 2.0, 1.3
    joint = PendulumJoint(inertia=1.0, damping=b0, torque=PolynomialTorque(k, 0.0), forcing=Harmonic(0.3, w))
    hb = mhbm.HarmonicBalance(joint, harmonics=3)
    z = hb.solve(w)
    mult = hb.floquet_multipliers(z[None], np.array([w]), steps=1024)[0]  # RK4 error ~1e-10
    period = 2 * np.pi / w
    wd = np.sqrt(k - b0**2 / 4)
    expected = np.exp((-b0 / 2 + 1j * wd) * period)
    assert np.sort_complex(mult) == pytest.approx(np.sort_complex(np.array([expected, np.conj(expected)])), rel=1e-9)
    assert np.prod(mult).real == pytest.approx(np.exp(-b0 * period), rel=1e-10)  # Liouville


# --------------------------------------------------------------------------- against the time domain
#
# The reference is the periodic orbit of the equation of motion itself, found in the time
# domain by shooting: Newton on the stroboscopic map y0 -> y(T) with the monodromy matrix from
# the variational equations, integrated with batched fixed-step RK4 (1024 steps per period;
# halving the step changes the orbit's start state by < 1e-7 here, far below the 1 %
# compared). Newton starts from the 11-harmonic state, which only selects *which* orbit is
# found: the converged orbit (|y(T) - y0| < 1e-11) is that of the integration, stable or not,
# and a stable one is the steady state an integration after its transient settles on
# (shown separately below from rest). Frequencies are 5 % or more away from the folds.

BARRIER_KW = {"max_amplitude": 0.9 * SOFT_BARRIER}
ORBIT_CASES = {
    "hardening-tau1": (HARD, [1.0, 2.5, 4.0, 5.0, 6.5], {"max_amplitude": 10.0}),
    "softening-tau3": (SOFT, [2.5, 3.0, 3.6, 4.5], BARRIER_KW),
}


def _shoot(joint, omega, y0, steps=1024, max_iter=20, tol=1e-11):
    """Periodic orbits of a batch (frequencies omega (m,), starts y0 (2, m)); returns
    (start states (2, m), half peak-to-peak amplitudes (m,), Floquet multipliers (m, 2))."""
    b0, t0 = joint.damping / joint.inertia, joint.forcing.amplitude / joint.inertia
    w = np.asarray(omega, dtype=float)

    def rhs(tau, s):
        k = tangent_stiffness(joint, s[0])
        return np.stack([s[1] / w, (t0 * np.cos(tau) - b0 * s[1] - restoring(joint, s[0])) / w,
                         s[4] / w, s[5] / w, (-k * s[2] - b0 * s[4]) / w, (-k * s[3] - b0 * s[5]) / w])

    h, m = 2 * np.pi / steps, y0.shape[1]
    for _ in range(max_iter):
        s = np.concatenate([y0, np.ones((1, m)), np.zeros((2, m)), np.ones((1, m))])  # x, v, dx/dx0, dx/dv0, dv/..
        xs = np.empty((steps + 1, m))
        xs[0] = s[0]
        for i in range(steps):
            s = rk4_step(rhs, i * h, s, h)
            xs[i + 1] = s[0]
        mono = np.stack([np.stack([s[2], s[3]], -1), np.stack([s[4], s[5]], -1)], -2)
        step = np.linalg.solve(mono - np.eye(2), -(s[:2] - y0).T[..., None])[..., 0].T
        y0 = y0 + step
        if np.max(np.abs(step)) < tol:
            return y0, half_peak_to_peak(xs), np.linalg.eigvals(mono)
    raise AssertionError("shooting did not converge")


@pytest.fixture(scope="module", params=sorted(ORBIT_CASES))
def orbits(request):
    """Every 11-harmonic solution at the case's frequencies and the time-domain orbit it selects."""
    joint, omegas, kwargs = ORBIT_CASES[request.param]
    lo, hi = min(omegas) * 0.8, max(omegas) * 1.1
    directions = ((lo, hi),) if joint is HARD else ((lo, hi), (hi, lo))  # hardening: one S-shaped branch
    branches = [mhbm.continue_branch(joint, a, b, harmonics=11, stability=False, **kwargs) for a, b in directions]
    hb = mhbm.HarmonicBalance(joint, 11)
    found = []
    for w in omegas:
        sols = []
        for b in branches:
            for i in np.nonzero(np.diff(np.sign(b.omega - w)))[0]:
                z = hb.solve(w, b.coefficients[i])
                if all(np.linalg.norm(z - other) > 1e-8 for other in sols):
                    sols.append(z)
        assert len(sols) in (1, 3)
        found += [(w, z) for z in sols]
    W = np.array([w for w, _ in found])
    Z = np.array([z for _, z in found])
    e0 = hb.basis(np.array(0.0))
    y0 = np.stack([Z @ e0, W * ((Z @ hb.D.T) @ e0)])  # x(0), dx/dt(0) = w dx/dtau
    case = replace(joint, forcing=replace(joint.forcing, frequency=W))
    start, amp, mult = _shoot(case, W, y0)
    return SimpleNamespace(name=request.param, joint=joint, omega=W, z11=Z, start=start, amplitude=amp,
                           multipliers=mult, stable=np.max(np.abs(mult), axis=1) < 1.0)


@pytest.mark.parametrize("harmonics, rtol", [(5, 0.01), (11, 1e-6)])
def test_multi_harmonic_balance_matches_the_time_domain_orbits(orbits, harmonics, rtol):
    """H = 5 within the issue's 1 % on every stable orbit (both branches where bistable), the
    unstable middle ones too; H = 11 within 1e-6, so the 1 % is not a loose fit of both.
    (Measured: H = 1, 3, 5, 7, 11 deviate by at most 2.0e-2, 1.7e-3, 7.0e-5, 2.8e-6, 4.3e-9 for
    tau1 and 1.7e-2, 1.0e-3, 3.4e-5, 1.1e-6, 1.2e-9 for tau3: the one-term balance fails 1 %.)"""
    hb = mhbm.HarmonicBalance(orbits.joint, harmonics)
    for w, z11, ref, stable in zip(orbits.omega, orbits.z11, orbits.amplitude, orbits.stable):
        z = hb.solve(w, z11[: hb.n])  # Newton at this H from the truncated 11-harmonic solution
        amp = float(half_peak_to_peak(hb.signal(z, 4096)))
        assert amp == pytest.approx(ref, rel=rtol), (orbits.name, w, stable)
        if orbits.joint is SOFT:
            assert np.max(np.abs(hb.signal(z))) < SOFT_BARRIER  # stays in the single well
    assert np.sum(orbits.stable) >= len(set(orbits.omega)) + 1  # a bistable frequency on both branches


def test_floquet_labels_agree_with_the_shooting_monodromy(orbits):
    """Floquet multipliers of the 11-harmonic balance (its own RK4 over the balanced orbit)
    against the monodromy of the time-domain orbit; at bistable frequencies the middle of
    the three solutions is the unstable one."""
    hb = mhbm.HarmonicBalance(orbits.joint, 11)
    mult = hb.floquet_multipliers(orbits.z11, orbits.omega)
    np.testing.assert_allclose(np.sort(np.abs(mult), axis=1), np.sort(np.abs(orbits.multipliers), axis=1), rtol=1e-5)
    assert np.array_equal(np.max(np.abs(mult), axis=1) < 1.0, orbits.stable)
    for w in np.unique(orbits.omega):
        at = np.nonzero(orbits.omega == w)[0]
        if at.size == 3:
            order = at[np.argsort(orbits.amplitude[at])]
            assert list(orbits.stable[order]) == [True, False, True], (orbits.name, w)


def test_integration_from_rest_settles_on_the_balanced_solution():
    # where the response is unique, an integration from rest (no HBM input) must find it:
    # 90 periods at w = 1 are 565 s, e^(-B0 t / 2) = 2e-4 of the start-up transient left
    w = 1.0
    hb = mhbm.HarmonicBalance(HARD, 7)
    z = hb.solve(w)
    case = replace(HARD, forcing=replace(HARD.forcing, frequency=w))
    settled = integrate_periods(case, np.zeros(2), 85, 128, sample_every=128)
    tail = integrate_periods(case, settled.y[-1], 5, 128)
    assert float(measure_trajectory(tail, 128).amplitude) == pytest.approx(
        float(half_peak_to_peak(hb.signal(z, 4096))), rel=1e-3)


def test_cable_law_small_forcing_approaches_the_linearised_response():
    # the cable law has no closed form; at small forcing its response is linear with stiffness tau'(0)
    torque = CableTorque(1, 2800.0, 20.0)
    inertia = 748.199e-6
    k0 = float(torque.stiffness(0.0)) / inertia
    w = 0.8 * np.sqrt(k0)
    for t0 in (1e-4, 1e-3):
        joint = PendulumJoint(inertia=inertia, damping=0.022, torque=torque, forcing=Harmonic(t0, w))
        hb = mhbm.HarmonicBalance(joint, 5)
        z = hb.solve(w)
        linear = (t0 / inertia) / np.hypot(k0 - w**2, 0.022 / inertia * w)
        amp = np.hypot(z[1], z[2])
        assert amp == pytest.approx(linear, rel=50 * (linear / 0.1) ** 2 + 1e-6)  # O(A^2) nonlinear correction
