"""Crossings and extremes of a sampled signal, read between the samples.

A time series stored at an output interval h carries the signal x and its derivative x'
(theta and omega, e and e'). Between two samples the cubic Hermite polynomial through
(x_k, x'_k) and (x_{k+1}, x'_{k+1}) is fourth-order accurate (error O(h^4 x'''')),
where linear interpolation of crossings is O(h^2) and the largest sample misses a peak by
O(h^2 x''). Both readers here use that cubic: ``hermite_crossings`` for the instants x
passes a level upwards, ``refined_extreme`` for the largest (or smallest) value.
"""

from __future__ import annotations

import numpy as np


def _hermite(s: np.ndarray, x0, x1, d0, d1, h) -> tuple[np.ndarray, np.ndarray]:
    """Value and d/ds of the cubic Hermite on one interval at s in [0, 1] (d0, d1 are dx/dt, h the step)."""
    s2, s3 = s * s, s * s * s
    value = (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * x1 + (s3 - s2) * h * d1
    slope = (6 * s2 - 6 * s) * x0 + (3 * s2 - 4 * s + 1) * h * d0 + (-6 * s2 + 6 * s) * x1 + (3 * s2 - 2 * s) * h * d1
    return value, slope


def hermite_crossings(t: np.ndarray, x: np.ndarray, dx: np.ndarray, level: float = 0.0) -> np.ndarray:
    """Instants at which x crosses ``level`` upwards, from the cubic Hermite through (x, dx) on each interval.

    The crossing is first placed by the secant, then refined by safeguarded Newton on the
    cubic (kept inside its interval), which converges in a few steps because the cubic is
    monotone near a simple crossing.
    """
    t, c, dx = np.asarray(t, float), np.asarray(x, float) - level, np.asarray(dx, float)
    k = np.flatnonzero((c[:-1] < 0) & (c[1:] >= 0))
    if k.size == 0:
        return np.empty(0)
    h = t[k + 1] - t[k]
    x0, x1, d0, d1 = c[k], c[k + 1], dx[k], dx[k + 1]
    s = np.clip(-x0 / (x1 - x0), 0.0, 1.0)
    for _ in range(30):
        value, slope = _hermite(s, x0, x1, d0, d1, h)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(slope > 0, value / slope, 0.0)
        s_new = np.clip(s - step, 0.0, 1.0)
        if np.max(np.abs(s_new - s)) < 1e-15:
            s = s_new
            break
        s = s_new
    return t[k] + s * h


def refined_extreme(t: np.ndarray, x: np.ndarray, dx: np.ndarray, largest: bool = True) -> tuple[float, float]:
    """(value, instant) of the largest (or smallest) x, refined between samples.

    The sampled extreme x_k is bracketed by the intervals [t_{k-1}, t_k] and [t_k, t_{k+1}];
    on each, the stationary points of the cubic Hermite (roots of its quadratic derivative
    inside the interval) are candidates, and the best candidate or sample is returned. At
    an end of the record with a nonzero slope the extreme is the end sample itself.
    """
    t, x, dx = np.asarray(t, float), np.asarray(x, float), np.asarray(dx, float)
    sign = 1.0 if largest else -1.0
    y, dy = sign * x, sign * dx
    k = int(np.argmax(y))
    best_value, best_time = float(y[k]), float(t[k])
    for j in (k - 1, k):
        if j < 0 or j + 1 >= t.size:
            continue
        h = t[j + 1] - t[j]
        x0, x1, d0, d1 = y[j], y[j + 1], h * dy[j], h * dy[j + 1]
        # p'(s) = a s^2 + b s + c
        a = 6 * x0 + 3 * d0 - 6 * x1 + 3 * d1
        b = -6 * x0 - 4 * d0 + 6 * x1 - 2 * d1
        c = d0
        roots = np.roots([a, b, c]) if abs(a) > 1e-300 else (np.array([-c / b]) if b else np.empty(0))
        for r in np.atleast_1d(roots):
            if abs(np.imag(r)) > 1e-12 or not 0.0 <= np.real(r) <= 1.0:
                continue
            s = np.array(np.real(r))
            value = float(_hermite(s, y[j], y[j + 1], dy[j], dy[j + 1], h)[0])
            if value > best_value:
                best_value, best_time = value, float(t[j] + s * h)
    return sign * best_value, best_time


def refined_max_abs(t: np.ndarray, x: np.ndarray, dx: np.ndarray) -> float:
    """max |x|, both extremes refined between samples (``refined_extreme``)."""
    return max(refined_extreme(t, x, dx)[0], -refined_extreme(t, x, dx, largest=False)[0])
