"""The compiled (numba) RK4 kernels against the numpy RK4 path and a tight DOP853.

Compiled and numpy take the same steps with the same operation order, so they must agree
to rounding (1e-12 here; cubes and the cable slope are evaluated differently); both must approach DOP853 at
rtol 1e-12 at RK4's fourth order. Small problems: the tests pay the kernels' compilation
(or their disk-cache load) once, not long integrations.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

pytest.importorskip("numba")

from fmu_src.model import (BaseExcitation, CableTorque, Gravity, Harmonic, PendulumJoint,  # noqa: E402
                           PolynomialTorque, rk4_grid, rk4_step, stack)
from fmu_src.model import compiled  # noqa: E402
from runner.backends.base import DivergenceError, SolverOptions, TimeGrid  # noqa: E402
from runner.backends.native import simulate_batch, use_compiled  # noqa: E402

N = 4
LAWS = {
    "polynomial": (PolynomialTorque(np.linspace(0.1, 0.4, N), 2.0), 1.0),
    "cable": (CableTorque(3, np.linspace(500.0, 900.0, N), 20.0), 0.01),  # stiff law: small inertia
}
SPAN = {"polynomial": 10.0, "cable": 2.0}  # s; the numpy cable law (complex step) is slow to evaluate


def joint(law: str, gravity: str, damping: float = 0.1) -> PendulumJoint:
    torque, inertia = LAWS[law]
    return PendulumJoint(inertia=np.full(N, inertia), damping=damping, torque=torque,
                         gravity=Gravity(gravity, 0.5, 0.4),
                         forcing=Harmonic(0.3, np.linspace(0.6, 2.4, N), 0.3, 0.01))


def case(batch: PendulumJoint, j: int) -> PendulumJoint:
    """Case j of a batch, as a scalar joint (for solve_ivp)."""
    from dataclasses import fields, replace

    def pick(obj):
        return replace(obj, **{f.name: float(np.broadcast_to(getattr(obj, f.name), (N,))[j])
                               for f in fields(obj) if isinstance(getattr(obj, f.name), (float, int, np.ndarray))})

    torque = pick(batch.torque)
    if isinstance(torque, CableTorque):
        torque = replace(torque, geometry=pick(torque.geometry))
    return replace(pick(batch), torque=torque, gravity=pick(batch.gravity), forcing=pick(batch.forcing))


Y0 = np.array([np.linspace(0.2, 0.8, N), np.zeros(N)])


@pytest.mark.parametrize("law", sorted(LAWS))
def test_kernel_torque_equals_the_model_law(law):
    torque, _ = LAWS[law]
    single = case(joint(law, "off"), 2).torque
    p = compiled.pack(PendulumJoint(inertia=1.0, torque=single)).params[0]
    d = np.linspace(-0.9, 0.9, 37)
    got = np.array([compiled.joint_torque(compiled.pack(PendulumJoint(1.0, torque=single)).law, p, x) for x in d])
    want = single.torque(d)
    np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13 * np.max(np.abs(want)))


@pytest.mark.parametrize("gravity", ["exact", "taylor", "off"])
@pytest.mark.parametrize("law", sorted(LAWS))
def test_compiled_equals_numpy_rk4(law, gravity, monkeypatch):
    monkeypatch.setattr(compiled, "PARALLEL_MIN_CASE_STEPS", 0)  # 2 threads even for this small batch
    j = joint(law, gravity)
    t = np.linspace(0.0, SPAN[law], 101)
    numpy_states = rk4_grid(j.rhs, t, Y0, 0.01)
    for threads in (1, 2):
        states = compiled.rk4_grid_batch(j, t, Y0, 0.01, threads=threads)
        assert states.shape == numpy_states.shape
        np.testing.assert_allclose(states, numpy_states, rtol=0, atol=1e-12)


@pytest.mark.parametrize("law", sorted(LAWS))
def test_compiled_converges_to_dop853_at_fourth_order(law):
    j = joint(law, "exact")
    t = np.linspace(0.0, SPAN[law], 11)
    ref = np.stack([solve_ivp(case(j, i).rhs, (0, SPAN[law]), Y0[:, i], method="DOP853", t_eval=t, rtol=1e-12,
                              atol=1e-14).y for i in range(N)], axis=-1)  # (2, n_t, N)
    ref = np.moveaxis(ref, 0, 1)
    h = 0.01 if law == "polynomial" else 0.001  # the cable joint is ~30x stiffer
    scale = np.max(np.abs(ref), axis=(0, 2), keepdims=True)  # per state variable
    errs = [np.max(np.abs(compiled.rk4_grid_batch(j, t, Y0, step) - ref) / scale) for step in (h, h / 2)]
    assert errs[1] < 1e-8  # relative to each state's range
    assert 12 < errs[0] / errs[1] < 20, errs  # 2^4 = 16 for a fourth-order method


def test_forced_periods_equal_numpy_rk4_in_the_forcing_phase():
    """The scheme of forced.phase_integration.integrate_periods, restated here with the numpy rk4_step (not
    called: integrate_periods itself is meant to use the compiled kernels)."""
    j = joint("polynomial", "exact")
    y0 = Y0[:, None, :] * np.array([1.0, -1.0])[None, :, None]  # batch (2, N): two starts per case
    omega = np.asarray(j.forcing.frequency)
    def rhs(tau, y):  # d y / d tau with tau = omega t
        return j.rhs(tau / omega, y) / omega

    h, tau0, y, want = 2 * np.pi / 40, 2 * np.pi, y0.copy(), [y0]
    for i in range(3 * 40):
        y = rk4_step(rhs, tau0 + i * h, y, h)
        if (i + 1) % 8 == 0:
            want.append(y)
    got = compiled.rk4_forced_periods(j, y0, 3, 40, sample_every=8, tau0=tau0)
    assert got.shape == (16, 2, 2, N)
    np.testing.assert_allclose(got, np.stack(want), rtol=0, atol=1e-12)
    # carrying the state by hand over two calls gives the same end state as one call
    half = compiled.rk4_forced_periods(j, y0, 1, 40, sample_every=40)
    rest = compiled.rk4_forced_periods(j, half[-1], 2, 40, sample_every=40, tau0=2 * np.pi)
    whole = compiled.rk4_forced_periods(j, y0, 3, 40, sample_every=40)
    np.testing.assert_allclose(rest[-1], whole[-1], rtol=0, atol=1e-13)


def test_simulate_batch_paths_agree_and_a_diverging_case_fails_alone():
    systems = [PendulumJoint(inertia=1.0, damping=0.05, torque=PolynomialTorque(1.0, y),
                             forcing=Harmonic(0.2, 1.3)) for y in (0.5, -50.0, 1.0)]
    grid, options = TimeGrid(t_end=8.0, dt=0.05), SolverOptions(method="rk4", step=0.01, theta_bound=10.0)
    initials = [np.array([1.0, 0.0])] * 3
    fast = simulate_batch(systems, initials, grid, options, compiled=True)
    slow = simulate_batch(systems, initials, grid, options, compiled=False)
    assert isinstance(fast[1], DivergenceError) and isinstance(slow[1], DivergenceError)
    assert str(fast[1]) == str(slow[1]) and "bound" in str(fast[1])  # same sample, same reason
    for i in (0, 2):
        assert set(fast[i].columns) == set(slow[i].columns)
        for name in fast[i].columns:
            np.testing.assert_allclose(fast[i][name], slow[i][name], rtol=0, atol=1e-12)


def test_unsupported_systems_and_short_batches_stay_on_numpy():
    other = BaseExcitation(inertia=1.0, torque=PolynomialTorque(1.0))
    pend = PendulumJoint(inertia=1.0, torque=PolynomialTorque(1.0), forcing=Harmonic(1.0, 1.0))
    assert not compiled.supports(other) and not compiled.supports(stack([other, other]))
    assert compiled.supports(stack([pend, pend]))
    assert not use_compiled([other, other], 10**6)
    assert not use_compiled([pend, pend], 10)
    assert use_compiled([pend, pend], 10**6)
    # the batch's total work decides, not its steps per case: 2,000 steps are numpy alone, compiled for 10^4 cases
    assert not use_compiled([pend], 2_000)
    assert use_compiled([pend] * 10_000, 2_000)


def test_check_runs_between_blocks(monkeypatch):
    """The deadline hook is called between kernel calls, so a time limit can stop a long batch."""
    monkeypatch.setattr(compiled, "STEPS_PER_CALL", 100)
    seen = []
    j = joint("polynomial", "off")
    compiled.rk4_grid_batch(j, np.linspace(0, 1, 11), Y0, 0.01, check=seen.append)  # 40 case-steps per interval
    assert seen == pytest.approx([0.2, 0.4, 0.6, 0.8, 1.0])

    def stop(t):
        raise TimeoutError(t)

    with pytest.raises(TimeoutError):
        compiled.rk4_grid_batch(j, np.linspace(0, 1, 11), Y0, 0.01, check=stop)


def test_without_numba_the_entry_points_fall_back_to_numpy(monkeypatch):
    j = joint("polynomial", "exact")
    t = np.linspace(0.0, 2.0, 21)
    fast_grid = compiled.rk4_grid_batch(j, t, Y0, 0.01)
    fast_periods = compiled.rk4_forced_periods(j, Y0, 1, 40, sample_every=4)
    monkeypatch.setattr(compiled, "numba", None)
    np.testing.assert_allclose(compiled.rk4_grid_batch(j, t, Y0, 0.01), fast_grid, rtol=0, atol=1e-12)
    np.testing.assert_allclose(compiled.rk4_forced_periods(j, Y0, 1, 40, sample_every=4), fast_periods,
                               rtol=0, atol=1e-12)


def test_threads_only_for_calls_with_enough_work():
    assert not compiled.parallel(2, 40, compiled.PARALLEL_MIN_CASE_STEPS - 1)
    assert not compiled.parallel(2, 1, 10**9) and not compiled.parallel(1, 40, 10**9)
    assert compiled.parallel(2, 40, compiled.PARALLEL_MIN_CASE_STEPS)
