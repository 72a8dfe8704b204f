"""runner.backends.lean_radau.LeanRadau: scipy's Radau without its per-call argument handling.

Why: the stiff two-inertia SEA study spends most of its Radau steps in scipy's wrappers (lu_factor,
lu_solve, norm, the dense output's checks); LeanRadau calls what they end in. It must be scipy's
Radau to the bit: every step's t and y, the step-size history and the dense output are compared with
``scipy.integrate.Radau`` itself, on a stiff system (rejected steps, Jacobian refreshes and restarted
Newton iterations all happen), with a given Jacobian, and on a blow-up (the same error). The accuracy
of Radau itself is checked against DOP853 at tight tolerances (an independent method).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import DOP853, Radau, solve_ivp

from fmu_src.model import Gravity, Harmonic, PolynomialTorque, SeriesElastic
from runner.backends.lean_radau import LeanRadau

# thesis Ch. 6.3 SEA in SI: a stiff joint between a light motor and the pendulum (ch6_3_two_inertia_si)
SEA = SeriesElastic(5.54e-7, 7.464011e-4, 0.022, PolynomialTorque(1.3734157, 1.9261543),
                    Gravity("exact", 0.05138, 0.0932), Harmonic(0.0281, 1.8))
Y0 = np.array([0.0, 0.0, 0.01, 0.0])


def _fun(t, y):
    return SEA.rhs(t, y.tolist())


def _walk(solver, probes: int = 5):
    """(t, y, h_abs, dense samples) after every step until the end."""
    out = []
    while solver.status == "running":
        solver.step()
        sol = solver.dense_output()
        s = np.linspace(solver.t_old, solver.t, probes)
        out.append((solver.t, solver.y.copy(), solver.h_abs, sol(s)))
    return out, solver.status


@pytest.mark.parametrize("jac", [None, "given"])
def test_lean_radau_takes_scipys_steps_bitwise(jac):
    kwargs = dict(rtol=1e-7, atol=1e-9)
    if jac == "given":
        kwargs["jac"] = lambda t, y: _numeric_jacobian(t, y)
    ours, ours_status = _walk(LeanRadau(_fun, 0.0, Y0, 0.3, plain_fun=_fun, **kwargs))
    theirs, their_status = _walk(Radau(_fun, 0.0, Y0, 0.3, **kwargs))
    assert ours_status == their_status == "finished"
    assert len(ours) == len(theirs) > 100
    for (t1, y1, h1, d1), (t2, y2, h2, d2) in zip(ours, theirs):
        assert t1 == t2 and h1 == h2
        np.testing.assert_array_equal(y1, y2)
        np.testing.assert_array_equal(d1, d2)


def test_lean_radau_counts_work_as_scipy_does():
    ours = LeanRadau(_fun, 0.0, Y0, 0.1, plain_fun=_fun, rtol=1e-7, atol=1e-9)
    theirs = Radau(_fun, 0.0, Y0, 0.1, rtol=1e-7, atol=1e-9)
    _walk(ours), _walk(theirs)
    assert (ours.nfev, ours.njev, ours.nlu) == (theirs.nfev, theirs.njev, theirs.nlu)
    assert ours.njev > 1 and ours.nlu > 2  # the Jacobian was refreshed, the matrices refactored


def _numeric_jacobian(t, y):
    f0, eps = np.asarray(_fun(t, y)), 1e-7
    cols = []
    for i in range(y.size):
        dy = np.zeros_like(y)
        dy[i] = eps * max(1.0, abs(y[i]))
        cols.append((np.asarray(_fun(t, y + dy)) - f0) / dy[i])
    return np.stack(cols, axis=1)


def test_lean_radau_is_as_accurate_as_an_independent_method():
    t = np.linspace(0.0, 0.3, 31)
    solver = LeanRadau(_fun, 0.0, Y0, 0.3, plain_fun=_fun, rtol=1e-9, atol=1e-12)
    samples, k = [], 0
    while solver.status == "running":
        solver.step()
        upto = int(np.searchsorted(t, solver.t, side="right"))
        if upto > k:
            samples.append(solver.dense_output()(t[k:upto]))
            k = upto
    ours = np.hstack(samples)
    reference = solve_ivp(lambda s, y: SEA.rhs(s, y), (0.0, 0.3), Y0, method="DOP853", t_eval=t,
                          rtol=1e-13, atol=1e-15).y
    error = np.max(np.abs(ours[2] - ours[0] - (reference[2] - reference[0])))  # the joint deflection e
    assert error < 1e-8, error


def test_lean_radau_fails_on_a_blow_up_as_scipy_does():
    def blows(t, y):
        return np.array([y[1], 1e300 * y[0] * abs(y[0])])

    errors = []
    for make in (lambda: LeanRadau(blows, 0.0, np.array([1.0, 0.0]), 10.0, plain_fun=blows),
                 lambda: Radau(blows, 0.0, np.array([1.0, 0.0]), 10.0)):
        solver = make()
        with np.errstate(all="ignore"):
            try:
                while solver.status == "running":
                    solver.step()
                errors.append((solver.status, None))
            except ValueError as exc:
                errors.append(("raised", str(exc)))
    assert errors[0] == errors[1]
