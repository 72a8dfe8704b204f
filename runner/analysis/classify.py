"""Period of a forced response from its stroboscopic (Poincare) map, and the verdict periodic / chaotic.

A response of period p (p forcing periods) returns to the same stroboscopic point
every p-th sample. The test is relative to the attractor size: the points must repeat
to ``rtol`` times the extent of the trajectory over the whole window. The smallest such
p up to ``max_period`` is the period; otherwise the response is "not periodic" (which
alone does not mean chaotic: that also needs a positive, converged Lyapunov exponent).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fmu_src.model import PendulumJoint

from .forced.period_lanes import RK4, PeriodEngine
from .forced.phase_integration import PhaseTrajectory
from .forced.poincare import PeriodResult, stroboscopic_period
from .lyapunov import LyapunovEstimate


@dataclass(frozen=True)
class ResponseClass:
    """Period and Lyapunov verdict of one forcing case."""

    period: PeriodResult
    lyapunov: LyapunovEstimate | None
    strobe: np.ndarray  # the stroboscopic points the period was read from

    @property
    def label(self) -> str:
        return response_label(self.period, self.lyapunov)


def response_label(period: PeriodResult, lyapunov: LyapunovEstimate | None, index=()) -> str:
    """'period-p', 'chaotic' (not periodic, exponent positive and converged) or 'not periodic'."""
    if period.period is not None:
        return period.label
    if lyapunov is not None and bool(np.asarray(lyapunov.is_chaotic)[index]):
        return "chaotic"
    return "not periodic"


@dataclass(frozen=True)
class ForcedRun:
    """A batch of forced cases integrated through a transient, a window and a Lyapunov run.

    Arrays keep the batch shape of the joint trailing; ``periods`` and ``settled_at`` are
    per case in flat (C) order.
    """

    transient: PhaseTrajectory  # from y0, sampled every ``sample_every`` steps
    window: PhaseTrajectory  # the classification window after the transient, every step
    periods: list[PeriodResult]
    settled_at: list[int | None]  # first stroboscopic index (from t = 0) from which the period repeats
    lyapunov: LyapunovEstimate | None
    steps_per_period: int
    # "floquet" (all cases periodic), "benettin" (running average), "none", or the engine's own (an FMU's
    # "floquet (finite differences)")
    lyapunov_method: str = "benettin"

    @property
    def strobe(self) -> np.ndarray:
        return self.window.y[:: self.steps_per_period]


def run_forced(joint: PendulumJoint, y0: np.ndarray, transient_periods: int = 500, window_periods: int = 64,
               steps_per_period: int = 256, max_period: int = 16, rtol: float = 1e-6,
               lyapunov_periods: int | None = 1000, sample_every: int = 1,
               floquet_for_periodic: bool = True, engine: PeriodEngine = RK4) -> ForcedRun:
    """Integrate every case of a (batched) joint, classify its stroboscopic map, estimate its exponent.

    Each case's attractor size is the extent of its window trajectory; its period is the
    smallest p <= max_period that repeats to ``rtol`` of that size over the whole window. The
    transient length actually needed is detected afterwards (``settled_at``): the first
    stroboscopic point from which the found period repeats to the same tolerance, which
    tells whether the stated transient was long enough. The Lyapunov run continues from the
    window's end; ``lyapunov_periods`` None or 0 skips it. When every case is periodic (and
    ``floquet_for_periodic``), the exponent comes from the Floquet multipliers of the orbit
    instead (exact, a few periods); otherwise every case gets the running (Benettin) estimate
    over ``lyapunov_periods``. On an ``engine`` without tangent dynamics (an FMU) the exponent is
    what the engine gives (``PeriodEngine.exponent``: Floquet by finite differences, or none).
    """
    if window_periods < 2 * max_period + 1:
        raise ValueError(f"window_periods must be >= 2 max_period + 1 = {2 * max_period + 1}")
    with np.errstate(over="ignore", invalid="ignore"), engine.lanes(joint, y0, steps_per_period) as run:
        transient = run.advance(transient_periods, sample_every)
        window = run.advance(window_periods, tau0=transient.tau[-1])
    lanes = window.y.reshape(window.y.shape[:2] + (-1,))
    strobe = lanes[::steps_per_period]
    history = np.concatenate([transient.y[:: steps_per_period // sample_every], window.y[steps_per_period::
                                                                                         steps_per_period]])
    history = history.reshape(history.shape[:2] + (-1,))
    periods, settled = [], []
    for j in range(lanes.shape[2]):
        scale = float(np.max(np.ptp(lanes[:, :, j], axis=0))) if np.all(np.isfinite(lanes[:, :, j])) else 0.0
        res = stroboscopic_period(strobe[:, :, j], scale, max_period, rtol)
        periods.append(res)
        settled.append(None if res.period is None else first_repeat(history[:, :, j], res.period, rtol * res.scale))
    scales = np.array([r.scale for r in periods]).reshape(window.y.shape[2:])
    lyap, method = engine.exponent(joint, window.y[-1], [r.period for r in periods], scales, steps_per_period,
                                   lyapunov_periods, floquet_for_periodic)
    return ForcedRun(transient, window, periods, settled, lyap, steps_per_period, method)


def first_repeat(points: np.ndarray, period: int, tol: float) -> int:
    """First index n0 with |P[n + period] - P[n]| <= tol for every n >= n0 (points (n, 2))."""
    d = np.linalg.norm(points[period:] - points[:-period], axis=1)
    bad = np.nonzero(~(d <= tol))[0]
    return 0 if bad.size == 0 else int(bad[-1] + 1)


def classify_response(joint: PendulumJoint, y0: np.ndarray, transient_periods: int = 500, window_periods: int = 200,
                      steps_per_period: int = 256, max_period: int = 16, rtol: float = 1e-6,
                      lyapunov_periods: int | None = 2000) -> ResponseClass:
    """Integrate a scalar case, classify its stroboscopic map and (optionally) estimate its largest exponent.

    The window's trajectory (every step) sets the attractor size. The Lyapunov estimate
    starts from the end of the classification window; ``lyapunov_periods=None`` skips it.
    """
    run = run_forced(joint, y0, transient_periods, window_periods, steps_per_period, max_period, rtol,
                     lyapunov_periods, sample_every=steps_per_period)
    return ResponseClass(period=run.periods[0], lyapunov=run.lyapunov, strobe=run.strobe)
