"""hbm_vs_time on the compiled RK4: its recorded error bound against an independent DOP853 integration.

The kind's RK4 reference records ``integration_error``, a Richardson (step-halving) estimate on
the closed RK4 orbit plus the measured periods' distance from it. These tests hold that number
to scipy's DOP853 at rtol 1e-11 on the written-out equation: on a coarse grid the estimate must
be the true error (not merely above it), and on the studies' grid the two integrations' steady
states must agree to within it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from runner.analysis.forced.phase_integration import integrate_periods
from runner.kinds import get_kind
from runner.kinds._build import pendulum
from runner.kinds.hbm_vs_time import rk4_error_bound
from runner.study import load_study_text

C, Y, B, T0, W = 1.83562889, 2.574387696, 0.15, 0.6699, 2.2  # tau1, normalised Ch. 4 form, B0 = 0.15: bistable

STUDY = f"""\
name: bistable
kind: hbm_vs_time
model: {{inertia: 1.0, damping: {B}, torque: {{law: polynomial, a: {C}, y: {Y}}}}}
forcing: {{amplitude: {T0}, frequency: {W}}}
harmonics: 9
integration: {{method: rk4, substeps: SUB, steps_per_period: SPP, settle_tol: 1.0e-11, measure_periods: 2}}
sweep:
  parameters:
    start: [given, one_term_state]
"""


PERIODS = 160  # of the DOP853 reference: its transient decays by exp(-B/2 * 160 * 2 pi / W) = e^-34


@lru_cache(maxsize=None)
def _dop853_last_periods(theta0: float, omega0: float):
    """x'' + b x' + c x + y x^3 = t0 cos(w t), written out here, by DOP853 (rtol 1e-11) from (theta0, omega0):
    dense output of its last two periods, on the steady orbit."""
    period = 2 * np.pi / W
    return solve_ivp(lambda s, q: [q[1], T0 * np.cos(W * s) - B * q[1] - C * q[0] - Y * q[0] ** 3],
                     ((PERIODS - 2) * period, PERIODS * period), _dop853_state(theta0, omega0), method="DOP853",
                     rtol=1e-11, atol=1e-13, dense_output=True).sol


@lru_cache(maxsize=None)
def _dop853_state(theta0: float, omega0: float) -> np.ndarray:
    period = 2 * np.pi / W
    return solve_ivp(lambda s, q: [q[1], T0 * np.cos(W * s) - B * q[1] - C * q[0] - Y * q[0] ** 3],
                     (0.0, (PERIODS - 2) * period), [theta0, omega0], method="DOP853", rtol=1e-11,
                     atol=1e-13).y[:, -1]


def _dop853_orbit(theta0: float, omega0: float, t: np.ndarray) -> np.ndarray:
    """theta on the DOP853 steady orbit at the phases w t (mod 2 pi) of ``t``."""
    period = 2 * np.pi / W
    return _dop853_last_periods(float(theta0), float(omega0))((PERIODS - 2) * period + np.mod(t, period))[0]


def _cases(spp: int, sub: int):
    return load_study_text(STUDY.replace("SUB", str(sub)).replace("SPP", str(spp))).cases


def _measured(result) -> tuple[np.ndarray, np.ndarray]:
    t, theta = result.trajectory.time, result.trajectory.columns["theta"]
    keep = t >= result.scalars["measure_start_time"]
    return t[keep], theta[keep]


@pytest.mark.parametrize("spp,sub", [(24, 1), (32, 1)])
def test_the_recorded_error_is_the_true_rk4_error_on_a_coarse_grid(spp, sub):
    """Coarse steps, tight settling: the error is RK4's alone and large enough to see; the estimate must
    match it within the O(h) of Richardson's leading-term assumption, on both branches."""
    kind = get_kind("hbm_vs_time")
    for case in _cases(spp, sub):
        res = kind.run_case(case)
        t, theta = _measured(res)
        start = res.trajectory.columns["theta"][0], res.trajectory.columns["omega"][0]
        true = float(np.max(np.abs(theta - _dop853_orbit(*start, t))))
        est = res.scalars["integration_error"]
        assert true > 1e-6  # the RK4 error dominates DOP853's and the settling's by orders of magnitude
        print(f"{case.start}: true {true:.3e}, estimate {est:.3e}, ratio {est / true:.3f}")
        assert 0.8 * true <= est <= 1.25 * true, (case.start, true, est)


def test_on_a_fine_grid_rk4_and_dop853_agree_within_the_recorded_bound():
    """The grid of the ch5_3_beyond studies (128 samples, 4 steps each): bound and difference both tiny."""
    kind = get_kind("hbm_vs_time")
    for case in _cases(128, 4):
        res = kind.run_case(case)
        t, theta = _measured(res)
        start = res.trajectory.columns["theta"][0], res.trajectory.columns["omega"][0]
        diff = float(np.max(np.abs(theta - _dop853_orbit(*start, t))))
        est = res.scalars["integration_error"]
        assert est < 1e-8  # six orders of magnitude below the claims' 0.01 and 0.008 rad
        print(f"{case.start}: |rk4 - dop853| {diff:.3e}, estimate {est:.3e}")
        assert diff <= est + 1e-10, (case.start, diff, est)  # 1e-10: DOP853's own error at rtol 1e-11


def test_the_bound_counts_an_unfinished_transient_and_is_recorded_only_for_rk4():
    # the first 3 periods from rest are far from the orbit: the bound must say so, not hide it in Richardson's term
    joint = pendulum(_cases(64, 1)[0].model, _cases(64, 1)[0].forcing)
    y = integrate_periods(joint, np.zeros(2), 3, 64).y
    assert rk4_error_bound(joint, y, 64, 1) > 1e-2
    text = STUDY.replace("method: rk4, substeps: SUB, ", "").replace("SPP", "32").replace(
        "settle_tol: 1.0e-11", "transient_periods: 5")
    assert "integration_error" not in get_kind("hbm_vs_time").run_case(load_study_text(text).cases[0]).scalars
