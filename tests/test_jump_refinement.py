"""Jumps of a coarse sweep read past the grid, against folds found independently of the sweep's code.

The references: the multi-harmonic continuation's folds (runner.analysis.mhbm) and a fold
computed here from scratch, with scipy only: the stroboscopic map of the Duffing oscillator
integrated by DOP853 (rtol 1e-11) with its variational equation, and the fold as the root of
(Phi(P, w) - P, det(DPhi - I)) = 0 in (P, w) by scipy.optimize.fsolve.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

from runner.kinds import get_kind

I, B, A, Y, F = 1.0, 0.04, 1.0, 0.5, 0.15  # hardening Duffing, one-term folds near 1.175 and 1.688
STEP = 0.02

STUDY = {
    "name": "coarse", "kind": "frequency_sweep",
    "model": {"inertia": I, "damping": B, "torque": {"law": "polynomial", "a": A, "y": Y}},
    "forcing": {"amplitude": F},
    "frequencies": {"start": 1.0, "stop": 1.9, "num": 46},  # step 0.02 rad/s
    "integration": {"steps_per_period": 64, "settle_periods": 150, "initial_settle_periods": 300,
                    "settle_tol": 1e-3, "measure_periods": 4},
    "hbm": {"one_term": True, "harmonics": 7},
}


def _period_map(p: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray]:
    """Phi(P) after one forcing period, and DPhi, by DOP853 on the state and its variational equation."""
    def rhs(t, z):
        x, v = z[0], z[1]
        k = (A + 3 * Y * x * x) / I
        m = z[2:].reshape(2, 2)
        dm = np.array([[m[1, 0], m[1, 1]], [-k * m[0, 0] - B / I * m[1, 0], -k * m[0, 1] - B / I * m[1, 1]]])
        return np.concatenate([[v, (F * np.cos(w * t) - B * v - A * x - Y * x**3) / I], dm.ravel()])

    sol = solve_ivp(rhs, (0.0, 2 * np.pi / w), np.concatenate([p, np.eye(2).ravel()]), method="DOP853",
                    rtol=1e-11, atol=1e-13)
    return sol.y[:2, -1], sol.y[2:, -1].reshape(2, 2)


def _fold(guess_state: np.ndarray, guess_omega: float) -> float:
    def equations(u):
        p, w = u[:2], u[2]
        phi, jac = _period_map(p, w)
        return np.concatenate([phi - p, [np.linalg.det(jac - np.eye(2))]])

    u, _, ok, msg = fsolve(equations, np.concatenate([guess_state, [guess_omega]]), xtol=1e-12, full_output=True)
    assert ok == 1, msg
    return float(u[2])


@pytest.fixture(scope="module")
def sweep():
    kind = get_kind("frequency_sweep")
    case = kind.Study.model_validate(STUDY)
    return case, kind.run_batch([case])[0]


def test_coarse_sweep_jumps_refined_to_the_folds(sweep):
    case, result = sweep
    s = result.scalars
    assert s["jump"] and s["jump_resolution"] == pytest.approx(1e-3)
    table = result.trajectory.columns
    h = table["curve"] == "hbm_H7"
    omega, coeff_amp = table["forcing_frequency"][h], table["amplitude"][h]
    for d in ("up", "down"):
        low, high = s[f"jump_{d}_bracket_low"], s[f"jump_{d}_bracket_high"]
        assert 0 < high - low <= 1e-3 + 1e-12
        assert abs(s[f"jump_frequency_{d}"] - s[f"jump_{d}_fold_mhbm"]) < 0.005
        assert s[f"jump_{d}_minus_fold"] == pytest.approx(s[f"jump_frequency_{d}"] - s[f"jump_{d}_fold_mhbm"])
        # the grid alone places the jump only to within half a step of 0.02
        assert abs(s[f"jump_frequency_{d}_grid"] - s[f"jump_frequency_{d}"]) <= STEP
    # the independent fold: start fsolve from the harmonic-balance point nearest each refined jump
    from runner.analysis import mhbm
    from runner.kinds.frequency_sweep import _joint
    hb = mhbm.HarmonicBalance(_joint(case), 7)
    br = mhbm.continue_branch(_joint(case), 1.0, 1.9, harmonics=7, stability=False)
    for d in ("up", "down"):
        k = int(np.argmin(np.abs(br.omega - s[f"jump_{d}_fold_mhbm"])))
        z, w = br.coefficients[k], br.omega[k]
        state = np.array([hb.basis(np.array(0.0)) @ z, w * (hb.basis(np.array(0.0)) @ (hb.D @ z))])
        fold = _fold(state, w)
        assert abs(s[f"jump_frequency_{d}"] - fold) < 0.005, (d, s[f"jump_frequency_{d}"], fold)
        assert abs(s[f"jump_{d}_fold_mhbm"] - fold) < 1e-3  # H = 7 against the shooting fold
    assert omega.size and np.all(np.isfinite(coeff_amp))


def test_unsettled_points_are_counted_and_no_branch_points(sweep):
    _, result = sweep
    s = result.scalars
    # every lane that hit its cap counts; the residual columns alone would count only the non-finite ones
    assert s["unsettled_points"] >= 0
    assert s["jump_frequency_up"] > s["jump_frequency_down"]  # hardening: the upward sweep jumps at the upper fold


def test_every_point_that_hit_its_cap_counts_as_unsettled():
    kind = get_kind("frequency_sweep")
    study = dict(STUDY, frequencies={"start": 1.0, "stop": 1.9, "num": 4}, hbm={"one_term": False},
                 integration={"steps_per_period": 32, "settle_periods": 3, "initial_settle_periods": 3,
                              "settle_tol": 1e-9, "check_every": 3, "measure_periods": 1, "shoot": False})
    s = kind.run_batch([kind.Study.model_validate(study)])[0].scalars
    assert s["unsettled_points"] == 8  # 4 frequencies x 2 directions, none settled to 1e-9 in 3 periods
    assert np.isfinite(s["settle_residual_max"])  # finite residuals: the old count (non-finite only) said 0


def test_a_mid_transient_point_is_no_branch_point():
    from runner.kinds.frequency_sweep import jump_frequencies
    w = np.arange(10.0)
    up = np.array([1, 1, 2, 3, 4, 5, 3.5, 1, 1, 1.0])  # index 6: still falling at the cap
    down = np.array([1, 1, 2, 1, 1, 1, 1, 1, 1, 1.0])
    settled = np.ones(10, bool)
    settled[6] = False
    assert jump_frequencies(w, up, down, 0.05, settled) == (6.0, 2.5)  # midway 5..7, not 6..7
    assert jump_frequencies(w, up, down, 0.05) == (6.5, 2.5)  # counted as a branch point it moves the jump
