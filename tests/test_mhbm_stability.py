"""Floquet stability of harmonic-balance orbits (runner.analysis.mhbm_stability) against references built here.

The references use scipy only: each system's right-hand side is written out in this file and
integrated by DOP853 at rtol 1e-11 with its variational equation (not the project's
integrators or its shooting); folds and the period doubling are roots of
(Phi(P) - P, det(DPhi -+ I)) found by scipy.optimize.fsolve.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, fsolve

from duffing_reference import closed_orbit, period_map

from fmu_src.model import Harmonic, PendulumJoint, PolynomialTorque
from runner.analysis import mhbm
from runner.analysis.mhbm_stability import (critical_kind, hill_multipliers, shooting_multipliers,
                                            stability_changes)

# hardening Duffing x'' + 0.04 x' + x + 0.5 x^3 = 0.15 cos(w t): one-term folds near 1.175 and 1.688
HARD = dict(B=0.04, A=1.0, Y=0.5, F=0.15)
# double-well Duffing x'' + 0.3 x' - x + x^3 = g cos(1.2 t): the period-1 orbit in a well doubles between g = 0.26
# and 0.27 (Guckenheimer & Holmes' cascade)
WELL = dict(B=0.3, A=-1.0, Y=1.0, W=1.2)


def _start(hb: mhbm.HarmonicBalance, z: np.ndarray, w: float) -> np.ndarray:
    e0 = hb.basis(np.array(0.0))
    return np.array([e0 @ z, w * (e0 @ (hb.D @ z))])


def _lead(mu: np.ndarray) -> complex:
    return complex(mu[np.argmax(np.abs(mu))])


@pytest.fixture(scope="module")
def hard_branch():
    joint = PendulumJoint(1.0, HARD["B"], PolynomialTorque(HARD["A"], HARD["Y"]), forcing=Harmonic(HARD["F"], 1.0))
    return joint, mhbm.continue_branch(joint, 1.0, 1.9, harmonics=7)


def test_hill_multipliers_equal_the_dop853_monodromy_along_a_branch_with_folds(hard_branch):
    joint, br = hard_branch
    hb = mhbm.HarmonicBalance(joint, 7)
    seen = set()
    for k in range(0, br.omega.size, 16):
        z, w = br.coefficients[k], br.omega[k]
        hill = hill_multipliers(hb, z, w)
        p = closed_orbit(_start(hb, z, w), w, **HARD)
        exact = np.linalg.eigvals(period_map(p, w, **HARD)[1])
        np.testing.assert_allclose(np.sort(np.abs(hill)), np.sort(np.abs(exact)), rtol=1e-6)
        assert abs(_lead(hill) - _lead(exact)) < 1e-6 * abs(_lead(exact)) or np.iscomplex(_lead(exact))
        seen.add(bool(np.max(np.abs(exact)) > 1))
        shot = shooting_multipliers(joint, hb, z, w)
        assert shot.converged and shot.distance < 1e-4
        np.testing.assert_allclose(np.sort(np.abs(shot.multipliers)), np.sort(np.abs(exact)), rtol=1e-8)
    assert seen == {True, False}  # stable and unstable orbits were both compared


def test_a_duffing_branch_changes_stability_exactly_at_its_saddle_node_folds(hard_branch):
    joint, br = hard_branch
    changes = stability_changes(joint, br)
    assert [c.kind for c in changes] == ["fold", "fold"]
    # continued from w = 1.0 upward: the resonant branch loses stability at its upper fold, the middle branch
    # regains it at the lower fold
    assert [c.loses for c in changes] == [True, False]
    hb = mhbm.HarmonicBalance(joint, 7)
    for change in changes:
        assert abs(change.multiplier - 1.0) < 1e-8
        k = int(np.argmin(np.abs(br.omega - change.omega)))

        def fold(u):
            p, w = u[:2], u[2]
            phi, jac = period_map(p, w, **HARD)
            return np.concatenate([phi - p, [np.linalg.det(jac - np.eye(2))]])

        z, w = br.coefficients[k], br.omega[k]
        u, _, ok, msg = fsolve(fold, np.concatenate([_start(hb, z, w), [w]]), xtol=1e-12, full_output=True)
        assert ok == 1, msg
        assert change.omega == pytest.approx(u[2], abs=2e-6)  # 7 harmonics against the exact map's fold
        assert min(abs(f.omega - change.omega) for f in br.folds) < 1e-9


def _well_orbit(g: float, p: np.ndarray) -> np.ndarray:
    return closed_orbit(p, WELL["W"], WELL["B"], WELL["A"], WELL["Y"], g)


def _well_balance(g: float, p: np.ndarray, harmonics: int = 11):
    """The harmonic balance of the well orbit through P, started from the DOP853 orbit's own samples."""
    joint = PendulumJoint(1.0, WELL["B"], PolynomialTorque(WELL["A"], WELL["Y"]), forcing=Harmonic(g, 1.0))
    hb = mhbm.HarmonicBalance(joint, harmonics)
    w = WELL["W"]

    def rhs(t, y):
        return [y[1], g * np.cos(w * t) - WELL["B"] * y[1] - WELL["A"] * y[0] - WELL["Y"] * y[0] ** 3]

    t = 2 * np.pi / w * np.arange(hb.n_time) / hb.n_time
    x = solve_ivp(rhs, (0.0, 2 * np.pi / w), p, method="DOP853", rtol=1e-11, atol=1e-13, t_eval=t).y[0]
    return joint, hb, hb.solve(w, hb.P @ x)


def test_hill_multipliers_find_the_period_doubling_of_the_double_well_orbit():
    w = WELL["W"]
    p = np.array([1.0, 0.0])
    for _ in range(100):  # settle in the right well at g = 0.2 (period 1 there)
        p = period_map(p, w, WELL["B"], WELL["A"], WELL["Y"], 0.2)[0]
    p = _well_orbit(0.26, p)
    for g in (0.26, 0.28):
        p = _well_orbit(g, p)
        exact = np.linalg.eigvals(period_map(p, w, WELL["B"], WELL["A"], WELL["Y"], g)[1])
        _, hb, z = _well_balance(g, p)
        hill = hill_multipliers(hb, z, w)
        assert hill[0].imag == 0 and hill[0].real < 0  # a real negative multiplier leads
        assert hill[0].real == pytest.approx(min(exact.real), rel=1e-6)
    # the doubling: where the lead multiplier is -1, exact (fsolve on the map) against Hill's method (a root in g)
    def doubling(u):
        q, g = u[:2], u[2]
        phi, jac = period_map(q, w, WELL["B"], WELL["A"], WELL["Y"], g)
        return np.concatenate([phi - q, [np.linalg.det(jac + np.eye(2))]])

    p = _well_orbit(0.265, p)
    u, _, ok, msg = fsolve(doubling, np.concatenate([p, [0.265]]), xtol=1e-12, full_output=True)
    assert ok == 1, msg

    def lead_plus_one(g):
        _, hb, z = _well_balance(g, _well_orbit(g, p))
        return float(hill_multipliers(hb, z, w)[0].real) + 1.0

    g_hill = brentq(lead_plus_one, 0.26, 0.27, xtol=1e-10)
    assert g_hill == pytest.approx(u[2], abs=1e-7)
    _, hb, z = _well_balance(g_hill, _well_orbit(g_hill, p))
    assert critical_kind(hill_multipliers(hb, z, w)[0], turning=False) == "period doubling"


def test_critical_kinds():
    assert critical_kind(1.0 + 0j, turning=True) == "fold"
    assert critical_kind(1.0 + 0j, turning=False) == "branch point"
    assert critical_kind(-1.0 + 0j, turning=False) == "period doubling"
    assert critical_kind(np.exp(0.7j), turning=False) == "Neimark-Sacker"
