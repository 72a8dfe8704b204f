"""Steady-state measures of a forced response on a uniform grid over whole forcing periods.

Half peak-to-peak amplitude (parabolic refinement of the sampled extremes), first-harmonic
amplitude and phase lag (exact discrete Fourier projection, equivalent to least squares over
whole periods), mean, and the stroboscopic points of the measured window.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .phase_integration import TWO_PI, PhaseTrajectory
from .poincare import settle_index


def half_peak_to_peak(x: np.ndarray, periodic: bool = False) -> np.ndarray:
    """(max - min) / 2 along axis 0, extremes refined by a parabola through the top three samples.

    Sampling a smooth periodic signal at n points per period misses the true peak by
    O(1/n^2); the parabola brings that to O(1/n^4). With ``periodic``, x[:-1] spans whole
    periods of a periodic signal and x[-1] closes the last one (the samples integrate_periods
    gives): the window is then a circle, so an extreme at (or tied across) its ends is refined
    with its neighbours on the other side, and the result does not depend on where the
    window starts. Without it, an extreme at an end gets the parabola of the three samples next
    to it, centred one sample in (no longer O(1/n^4), and it depends on which end a tie picks).
    """
    return 0.5 * (_refined_extreme(x, periodic) + _refined_extreme(-x, periodic))


def _refined_extreme(x: np.ndarray, periodic: bool = False) -> np.ndarray:
    if periodic:
        x = x[:-1]  # the closing sample repeats x[0] one period on
        n = x.shape[0]
        i = np.argmax(x, axis=0)
        im, ip = (i - 1) % n, (i + 1) % n
    else:
        n = x.shape[0]
        i = np.clip(np.argmax(x, axis=0), 1, n - 2)
        im, ip = i - 1, i + 1
    xm = np.take_along_axis(x, im[None], 0)[0]
    x0 = np.take_along_axis(x, i[None], 0)[0]
    xp = np.take_along_axis(x, ip[None], 0)[0]
    denom = xm - 2.0 * x0 + xp
    with np.errstate(invalid="ignore", divide="ignore"):
        peak = np.where(denom < 0, x0 - 0.125 * (xp - xm) ** 2 / denom, x0)
    return np.maximum(peak, np.max(x, axis=0))


def first_harmonic(tau: np.ndarray, x: np.ndarray, forcing_phase: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Amplitude and lag phi of the first harmonic A cos(tau + forcing_phase - phi) of x(tau).

    ``tau`` must span an integer number of periods on a uniform grid (the endpoint
    excluded), which makes the discrete projection exact least squares.
    """
    extra = (slice(None),) + (None,) * (x.ndim - 1)
    arg = (tau + forcing_phase)[extra]
    a = 2.0 * np.mean(x * np.cos(arg), axis=0)
    b = 2.0 * np.mean(x * np.sin(arg), axis=0)
    return np.hypot(a, b), np.arctan2(b, a)


@dataclass(frozen=True)
class SteadyState:
    """Steady-state measures of one (or a batch of) response(s)."""

    amplitude: np.ndarray  # half peak-to-peak of theta [rad]
    first_harmonic: np.ndarray  # amplitude of the first harmonic [rad]
    phase: np.ndarray  # lag of the first harmonic behind the forcing [rad]
    mean: np.ndarray  # mean of theta over the measured periods [rad]
    strobe: np.ndarray  # stroboscopic points (n, 2, ...) over the measured periods
    transient_periods: int  # periods discarded
    settled: bool  # False if the transient was not detected to end (measured on the last half)
    n_periods: int  # periods measured


def steady_state(t: np.ndarray, theta: np.ndarray, theta_dot: np.ndarray, period: float,
                 transient: float | None = None, settle_tol: float = 1e-6, max_period: int = 1,
                 forcing_phase: float = 0.0) -> SteadyState:
    """Measure the steady state of a uniformly sampled response to forcing cos(2 pi t / period + phase).

    ``t`` must start at a forcing-phase zero and hold an integer number of samples per
    period. ``transient`` [s] is discarded (rounded up to whole periods); if None, the
    transient ends where successive stroboscopic points repeat (period <= max_period)
    to ``settle_tol`` times the response range. Trailing axes of theta are a batch.
    """
    t = np.asarray(t, dtype=float)
    dt = t[1] - t[0]
    spp_f = period / dt
    spp = int(round(spp_f))
    if abs(spp_f - spp) > 1e-6 * spp or not np.allclose(np.diff(t), dt, rtol=1e-9, atol=1e-12 * abs(t[-1])):
        raise ValueError("steady_state needs a uniform grid with an integer number of samples per period")
    y = np.stack([np.asarray(theta, dtype=float), np.asarray(theta_dot, dtype=float)], axis=1)
    strobe = y[::spp]
    n_per = strobe.shape[0] - 1
    settled = True
    if transient is not None:
        skip = int(np.ceil(transient / period - 1e-9))
    else:
        scale = float(np.max(np.ptp(y, axis=0))) or 1.0
        idx = settle_index(strobe, settle_tol * scale, max_period)
        if idx is None:
            skip, settled = n_per // 2, False
        else:
            skip = idx
    if skip >= n_per:
        raise ValueError(f"no whole period left after a transient of {skip} periods (have {n_per})")
    seg = y[skip * spp: n_per * spp]
    tau = TWO_PI * np.arange(seg.shape[0]) / spp
    amp1, ph = first_harmonic(tau, seg[:, 0], forcing_phase)
    return SteadyState(amplitude=half_peak_to_peak(y[skip * spp: n_per * spp + 1, 0], periodic=True), first_harmonic=amp1,
                       phase=ph, mean=np.mean(seg[:, 0], axis=0), strobe=strobe[skip:],
                       transient_periods=skip, settled=settled, n_periods=n_per - skip)


def measure_trajectory(traj: PhaseTrajectory, steps_per_period: int, forcing_phase: float = 0.0,
                       periodic: bool = True) -> SteadyState:
    """Steady-state measures of a whole PhaseTrajectory from ``integrate_periods`` (already settled).

    ``periodic``: the trajectory repeats over its whole periods (a settled orbit of p periods
    over a multiple of p), so its amplitude is measured on the circle (``half_peak_to_peak``);
    False for a window that does not close on itself (chaotic, or not a multiple of p).
    """
    y = traj.y
    n_per = (y.shape[0] - 1) // steps_per_period
    seg = y[: n_per * steps_per_period]
    tau = traj.tau[: n_per * steps_per_period] - traj.tau[0]
    amp1, ph = first_harmonic(tau, seg[:, 0], forcing_phase)
    whole = periodic and y.shape[0] == n_per * steps_per_period + 1  # whole periods and the sample closing them
    return SteadyState(amplitude=half_peak_to_peak(y[:, 0], periodic=whole), first_harmonic=amp1, phase=ph,
                       mean=np.mean(seg[:, 0], axis=0), strobe=y[::steps_per_period], transient_periods=0,
                       settled=True, n_periods=n_per)
