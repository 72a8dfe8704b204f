"""Stroboscopic (Poincare) points at tau = 2 pi n: their period, when they repeat, how far from the orbit.

A response of period p (p forcing periods) returns to the same stroboscopic point every p-th
sample; the tests are relative to the attractor size.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def stroboscopic_indices(n_samples: int, samples_per_period: int) -> np.ndarray:
    return np.arange(0, n_samples, samples_per_period)


def settle_index(points: np.ndarray, tol: float, max_period: int = 1, run: int = 3) -> int | None:
    """First stroboscopic index from which the points repeat with some period q <= max_period.

    ``points`` has shape (n, 2, ...); a point has settled when |P[m] - P[m - q]| <= tol
    for ``run`` consecutive m (all batch members). Returns None if it never settles.
    """
    n = points.shape[0]
    for q in range(1, max_period + 1):
        if n <= q + run:
            continue
        d = np.linalg.norm(points[q:] - points[:-q], axis=1)
        d = d.reshape(d.shape[0], -1).max(axis=1)
        ok = d <= tol
        # earliest index after which every remaining difference is below tol
        bad = np.nonzero(~ok)[0]
        start = 0 if bad.size == 0 else bad[-1] + 1
        if ok.size - start >= run:
            return int(start)
    return None


def scaled_strobe(points: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Stroboscopic points (n, 2, ...) as (theta, theta'/w): both parts in rad, comparable in size."""
    return np.stack([points[:, 0], points[:, 1] / omega], axis=1)


def settle_residual(points: np.ndarray, omega: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """Distance left to a period-1 orbit, extrapolated from the decay of successive stroboscopic steps.

    Near a stable orbit the step d_k = |P[k+1] - P[k]| shrinks geometrically, d_k ~ r^k, so
    the distance left is d r / (1 - r) (a geometric tail). r is read from the first and last
    steps of ``points`` (n >= 3, shape (n, 2, ...)); r >= 1 (not contracting: a period > 1,
    chaos, a slow start) gives inf. Relative to ``scale``; non-finite lanes (escaped) give 0.
    """
    p = scaled_strobe(points, omega)
    d = np.linalg.norm(np.diff(p, axis=0), axis=1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        r = (d[-1] / d[0]) ** (1.0 / max(1, d.shape[0] - 1))
        tail = np.where(r < 1.0, d[-1] * r / (1.0 - r), np.inf)
        tail = np.where(d[-1] == 0.0, 0.0, tail)
        rel = tail / scale
    return np.where(np.isfinite(points[-1]).all(axis=0), rel, 0.0)


@dataclass(frozen=True)
class PeriodResult:
    period: int | None  # None: not periodic up to max_period
    mismatch: float  # max |P[n + p] - P[n]| / scale for the period found (or the best p tried)
    scale: float  # attractor size used for the tolerance

    @property
    def label(self) -> str:
        return f"period-{self.period}" if self.period is not None else "not periodic"


def stroboscopic_period(points: np.ndarray, scale: float, max_period: int = 16, rtol: float = 1e-6) -> PeriodResult:
    """Smallest p <= max_period with |P[n + p] - P[n]| <= rtol * scale for every n of ``points`` (n, 2)."""
    points = np.asarray(points, dtype=float)
    if points.shape[0] < 2 * max_period + 1:
        raise ValueError(f"need at least {2 * max_period + 1} stroboscopic points for max_period={max_period}")
    if not np.all(np.isfinite(points)):
        return PeriodResult(None, np.inf, scale)
    scale = float(scale) if scale > 0 else 1.0
    best = (np.inf, None)
    for p in range(1, max_period + 1):
        mismatch = float(np.max(np.linalg.norm(points[p:] - points[:-p], axis=1))) / scale
        if mismatch <= rtol:
            return PeriodResult(p, mismatch, scale)
        best = min(best, (mismatch, p), key=lambda b: b[0])
    return PeriodResult(None, best[0], scale)
