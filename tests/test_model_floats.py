"""The model's float path (fmu_src.model.elementwise) and the adaptive solvers' loop of the native backend.

Why these tests: one case of scipy's adaptive solvers now runs the model's functions on plain floats and
through ``native.solve_on_grid`` (solve_ivp's loop without its event machinery), ~3x faster per case. That
must change no number: the float right-hand sides are held to the array ones on random states (the same
IEEE operations: equal to rounding, exactly here), the loop to solve_ivp itself (same steps, same samples,
same escape time), and both to an independent reference (the equations written out here, DOP853 at
rtol 1e-12). The cable law's float path takes the analytic slope of the compiled kernels: it is held to
the derivative of the law's potential.
"""

from __future__ import annotations

import math
import zlib

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fmu_src.model import (BaseExcitation, BaseMotion, CableTorque, Gravity, Harmonic, ParallelElastic,
                           PendulumJoint, PolynomialTorque, SeaErrorEquation, SeriesElastic)
from runner.backends.base import DivergenceError, SolverOptions
from runner.backends.native import float_rhs, solve_on_grid

ULP_RTOL = 4e-16  # the float path's operations are the array path's; libm and numpy may differ by an ulp

LAWS = {"polynomial": PolynomialTorque(1.3, 0.7), "softening": PolynomialTorque(2.0, -0.4),
        "cable": CableTorque(3, 6942.0, 20.0)}
GRAVITIES = {mode: Gravity(mode, 0.05138, 0.0932) for mode in ("off", "exact", "taylor")}


def systems():
    for law_name, law in LAWS.items():
        for mode, grav in GRAVITIES.items():
            drive = Harmonic(0.3, 1.7, 0.2, 0.01)
            yield f"pendulum-{law_name}-{mode}", PendulumJoint(0.0075, 0.02, law, grav, drive)
            yield f"base-{law_name}-{mode}", BaseExcitation(0.0075, 0.02, law, grav, BaseMotion(0.8, 1.3))
            yield f"sea-{law_name}-{mode}", SeriesElastic(0.0006, 0.0075, 0.02, law, grav, drive)
            yield f"pea-{law_name}-{mode}", ParallelElastic(0.0006, 0.0075, 0.02, law, grav, drive)
        yield f"error-{law_name}", SeaErrorEquation(0.0006, 0.0075, 0.02, law, Harmonic(0.3, 1.7))


SYSTEMS = dict(systems())


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_rhs_on_floats_equals_rhs_on_arrays(name):
    system = SYSTEMS[name]
    n = len(system.state_names)
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    states = rng.uniform(-1.2, 1.2, (200, n))
    times = rng.uniform(0.0, 40.0, 200)
    batched = np.asarray(system.rhs(times, states.T))  # the array path, all states at once
    # cable: analytic slope (floats) against the complex step, both exact to ~1e-15 of the torque's size
    # (a sum of terms can cancel to far less than that, hence a tolerance on the size of the column)
    cable = "cable" in name
    tol = 1e-13 if cable else ULP_RTOL
    atol = 1e-13 * np.max(np.abs(batched), axis=1) if cable else 1e-300
    for k in range(states.shape[0]):
        on_floats = float_rhs(system.rhs)(float(times[k]), states[k])
        assert isinstance(on_floats, np.ndarray) and on_floats.shape == (n,)
        for other in (batched[:, k], np.asarray(system.rhs(times[k], np.asarray(states[k])))):
            assert np.all(np.abs(on_floats - other) <= atol + tol * np.abs(other)), (on_floats, other)


def test_cable_torque_on_floats_is_the_derivative_of_its_potential():
    law = LAWS["cable"]
    h = 1e-6
    for delta in np.linspace(-1.1, 1.1, 23).tolist():
        on_float = law.torque(delta)
        assert isinstance(on_float, float)
        by_potential = (float(law.potential(delta + h)) - float(law.potential(delta - h))) / (2 * h)
        assert on_float == pytest.approx(by_potential, rel=1e-7, abs=1e-9)
        assert on_float == pytest.approx(float(law.torque(np.array([delta]))[0]), rel=1e-13, abs=1e-15)


def _reference_pendulum(t, y):
    """PendulumJoint(0.0075, 0.02, 1.3 d + 0.7 d^3, exact gravity, 0.3 cos(1.7 t + 0.2) + 0.01), by hand."""
    th, om = y
    force = 0.3 * math.cos(1.7 * t + 0.2) + 0.01
    acc = (force - 0.02 * om - 0.05138 * 9.81 * 0.0932 * math.sin(th) - (1.3 * th + 0.7 * th**3)) / 0.0075
    return [om, acc]


@pytest.mark.parametrize("method", ["dop853", "rk45", "lsoda", "radau"])
def test_solver_loop_reproduces_solve_ivp_and_the_reference(method):
    system = SYSTEMS["pendulum-polynomial-exact"]
    t = np.linspace(0.0, 6.0, 601)
    y0 = np.array([0.4, 0.0])
    options = SolverOptions(method=method, rtol=1e-9, atol=1e-11)
    ours = solve_on_grid(system.rhs, t, y0, options)

    def escaped(t_now, y):
        return options.theta_bound - abs(y[0])
    escaped.terminal = True
    scipy_name = {"dop853": "DOP853", "rk45": "RK45", "lsoda": "LSODA", "radau": "Radau"}[method]
    theirs = solve_ivp(system.rhs, (0.0, 6.0), y0, method=scipy_name, t_eval=t, rtol=1e-9, atol=1e-11,
                       events=escaped)
    np.testing.assert_array_equal(ours, theirs.y)  # same steps, same dense output: the same numbers
    reference = solve_ivp(_reference_pendulum, (0.0, 6.0), y0, method="DOP853", t_eval=t, rtol=1e-12,
                          atol=1e-14).y
    assert np.max(np.abs(ours - reference)) < 1e-6


def test_solver_loop_stops_where_solve_ivp_sees_the_escape():
    # softening joint pushed over its barrier: |theta| passes the bound
    system = PendulumJoint(1.0, 0.0, PolynomialTorque(1.0, -1.0), Gravity(), Harmonic(0.0, 1.0))
    t = np.linspace(0.0, 20.0, 201)
    y0 = np.array([0.0, 1.2])
    options = SolverOptions(method="dop853", rtol=1e-9, atol=1e-11, theta_bound=5.0)

    def escaped(t_now, y):
        return options.theta_bound - abs(y[0])
    escaped.terminal = True
    theirs = solve_ivp(system.rhs, (0.0, 20.0), y0, method="DOP853", t_eval=t, rtol=1e-9, atol=1e-11,
                       events=escaped)
    assert theirs.status == 1
    with pytest.raises(DivergenceError, match=f"at t = {theirs.t_events[0][0]:.6g} s"):
        solve_on_grid(system.rhs, t, y0, options)


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_float_rhs_closure_is_rhs_on_floats_bitwise(name):
    """System.float_rhs() (parameters read once) does the float path's operations: the same bits."""
    system = SYSTEMS[name]
    fast = system.float_rhs()
    if not isinstance(system, ParallelElastic):  # the configurations the solvers run have their closure
        assert fast is not system.rhs
    rng = np.random.default_rng(zlib.crc32(name.encode()) + 1)
    for k in range(200):
        y = rng.uniform(-1.2, 1.2, len(system.state_names)).tolist()
        t = float(rng.uniform(0.0, 40.0))
        np.testing.assert_array_equal(fast(t, y), system.rhs(t, y))
    blown = [math.inf] + [0.0] * (len(system.state_names) - 1)  # a blown-up state: NaN/inf as on arrays
    np.testing.assert_array_equal(np.asarray(fast(1.0, blown)), np.asarray(system.rhs(1.0, blown)))
    np.testing.assert_array_equal(np.asarray(system.rhs(1.0, blown)), system.rhs(1.0, np.array(blown)))


def test_float_rhs_falls_back_to_rhs_for_array_parameters():
    system = PendulumJoint(np.array([0.0075, 0.008]), 0.02, LAWS["polynomial"], GRAVITIES["exact"])
    assert system.float_rhs() == system.rhs
    law = PolynomialTorque(np.array([1.0, 2.0]), 0.5)
    assert law.torque_on_floats() == law.torque


@pytest.mark.parametrize("name", ["pendulum-polynomial-exact", "base-cable-taylor", "sea-softening-exact",
                                  "error-polynomial"])
@pytest.mark.parametrize("method", ["dop853", "lsoda", "radau"])
def test_solver_loop_on_the_closure_reproduces_solve_ivp(name, method):
    system = SYSTEMS[name]
    n = len(system.state_names)
    t = np.linspace(0.0, 4.0, 401)
    y0 = np.array([0.4, 0.0, 0.1, 0.0][:n])
    options = SolverOptions(method=method, rtol=1e-8, atol=1e-10)
    ours = solve_on_grid(system.rhs, t, y0, options, on_floats=system.float_rhs())
    scipy_name = {"dop853": "DOP853", "lsoda": "LSODA", "radau": "Radau"}[method]
    theirs = solve_ivp(system.rhs, (0.0, 4.0), y0, method=scipy_name, t_eval=t, rtol=1e-8, atol=1e-10)
    np.testing.assert_array_equal(ours, theirs.y)


@pytest.mark.parametrize("angle", [math.inf, -math.inf, math.nan])
def test_cable_torque_of_a_non_finite_float_is_nan_like_the_array_path(angle):
    """A blown-up angle gives NaN torque on one float as on an array (math.sin(inf) would raise)."""
    law = LAWS["cable"]
    assert math.isnan(float(law.torque(angle)))
    assert np.isnan(law.torque(np.array([angle]))).all()
