"""The downward jump of the thesis's tau1 sweep (Figs. 4.3, 4.5B, 4.6) against the stability of its branches.

Case: Eq. 4.1 with tau1, B0 = 0.0295, T0 = 0.6699 on the thesis studies' grid (0.6 to 6.6 rad/s,
step 0.3). The stored sweep reported its downward jump at 1.950-1.951 rad/s, 0.042 above the
H = 5 fold. The references here say why that is not physics: the lower branch's orbits are
stable down to the fold (DOP853 monodromy of orbits closed by Newton, written out in this file),
and the harmonic-balance branch changes stability only at its two folds (Hill's method), with no
period doubling or other loss between them.
"""

from __future__ import annotations

import numpy as np
import pytest

from duffing_reference import period_map as reference_map
from fmu_src.model import Harmonic, PendulumJoint, PolynomialTorque
from runner.analysis import mhbm
from runner.analysis.forced.jumps import refine_jump
from runner.analysis.mhbm_stability import stability_changes

B0, A0, Y0, T0 = 0.0295, 1.8356288902, 2.5743876963, 0.6699
JOINT = PendulumJoint(1.0, B0, PolynomialTorque(A0, Y0), forcing=Harmonic(T0, 1.0))


def period_map(p: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray]:
    return reference_map(p, w, B0, A0, Y0, T0)


def lower_orbit(w: float, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Newton on the DOP853 period map from p; the orbit's stroboscopic point and its multipliers."""
    for _ in range(30):
        phi, jac = period_map(p, w)
        step = np.linalg.solve(jac - np.eye(2), p - phi)
        p = p + step
        if np.linalg.norm(step) < 1e-12:
            break
    return p, np.linalg.eigvals(period_map(p, w)[1])


@pytest.fixture(scope="module")
def branch():
    return mhbm.continue_branch(JOINT, 0.6, 6.6, harmonics=5, max_amplitude=50.0)


def test_the_branch_changes_stability_only_at_its_two_folds(branch):
    changes = stability_changes(JOINT, branch)
    assert [c.kind for c in changes] == ["fold", "fold"]
    assert sorted(c.omega for c in changes) == pytest.approx(sorted(f.omega for f in branch.folds), abs=1e-9)


def test_the_lower_branch_is_stable_from_the_grid_point_down_to_the_fold(branch):
    low_fold = min(f.omega for f in branch.folds)
    hb = mhbm.HarmonicBalance(JOINT, 5)
    z = hb.solve(2.1)  # the homotopy from the linear response lands on the small-amplitude branch
    e0 = hb.basis(np.array(0.0))
    p = np.array([e0 @ z, 2.1 * (e0 @ (hb.D @ z))])
    for w in np.arange(2.1, low_fold, -0.01):  # carried in small steps, as a slow sweep would
        p, mu = lower_orbit(float(w), p)
        assert np.max(np.abs(mu)) < 1.0, w
    assert abs(p[0]) < 1.0  # still the small-amplitude orbit (the resonant one swings past 1.1 rad)


def test_the_refined_downward_jump_reaches_the_lower_fold(branch):
    low_fold = min(f.omega for f in branch.folds)
    hb = mhbm.HarmonicBalance(JOINT, 5)
    z = hb.solve(2.1)
    e0 = hb.basis(np.array(0.0))
    state = np.array([e0 @ z, 2.1 * (e0 @ (hb.D @ z))])
    amp = float(0.5 * np.ptp(hb.signal(z)))
    bracket = refine_jump(JOINT, state, 2.1, 1.8, amp, 3 * amp, 1e-3, 48, limit=0.6)
    assert abs(bracket.middle - low_fold) < 0.005
