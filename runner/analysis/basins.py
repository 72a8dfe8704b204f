"""Basins of attraction of one forcing case over a grid of initial conditions.

All initial conditions advance together as one RK4 batch (forcing phase time,
runner.analysis.forced). After the transient, each one's last stroboscopic points give its
period (classify.stroboscopic_period); attractors are identified by their stroboscopic
points: two initial conditions share an attractor when the last point of one lies
within ``match_rtol`` (relative to the attractor size) of a point of the other's cycle.
Labels: 0, 1, ... attractors in order of first appearance; -1 not periodic up to
max_period (chaotic or not yet settled); -2 diverged (non-finite state).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fmu_src.model import PendulumJoint

from .classify import stroboscopic_period
from .forced.period_lanes import RK4, PeriodEngine

NOT_PERIODIC = -1
DIVERGED = -2


@dataclass(frozen=True)
class Attractor:
    points: np.ndarray  # (period, 2) stroboscopic points of the cycle
    period: int
    count: int  # initial conditions of the grid that end on it


@dataclass(frozen=True)
class Basins:
    """Which attractor each initial condition of a grid ends on, and the attractors found."""

    theta0: np.ndarray  # (n_theta,)
    omega0: np.ndarray  # (n_omega,) initial angular velocities
    labels: np.ndarray  # (n_omega, n_theta) attractor index, NOT_PERIODIC or DIVERGED
    attractors: list[Attractor]


def basin_map(joint: PendulumJoint, theta0: np.ndarray, omega0: np.ndarray, transient_periods: int = 300,
              window_periods: int = 40, steps_per_period: int = 128, max_period: int = 8,
              rtol: float = 1e-5, match_rtol: float = 1e-4, escape: float = 1e6,
              engine: PeriodEngine = RK4) -> Basins:
    """Which attractor each initial condition (theta0[i], omega0[j]) ends on, for a scalar joint.

    ``rtol``: periodicity test of each initial condition; ``match_rtol``: distance (relative
    to the largest attractor) within which two cycles are the same attractor.
    ``escape``: |theta| above this counts as diverged (and goes on from rest so the batch stays
    finite; an FMU stops such a lane where it passes ``escape``). Every initial condition is a
    lane of one batch of ``engine``.
    """
    theta0, omega0 = np.asarray(theta0, dtype=float), np.asarray(omega0, dtype=float)
    th, om = np.meshgrid(theta0, omega0)
    y0 = np.stack([th.ravel(), om.ravel()])
    with engine.lanes(joint, y0, steps_per_period, escape) as lanes:
        settle = lanes.advance(transient_periods, steps_per_period)
        y_end = settle.y[-1]
        diverged = ~np.all(np.isfinite(y_end), axis=0) | (np.abs(y_end[0]) > escape)
        lanes.set_state(np.where(diverged, 0.0, y_end))
        window = lanes.advance(window_periods)
    strobe = window.y[::steps_per_period]  # (n_points, 2, n_ic)
    sizes = np.max(np.ptp(window.y, axis=0), axis=0)  # attractor extent per initial condition
    scale = float(np.max(sizes[~diverged])) if np.any(~diverged) else 1.0
    labels = np.full(y0.shape[1], NOT_PERIODIC, dtype=int)
    labels[diverged] = DIVERGED
    cycles: list[np.ndarray] = []
    counts: list[int] = []
    periods: list[int] = []
    for i in np.nonzero(~diverged)[0]:
        res = stroboscopic_period(strobe[:, :, i], scale, max_period, rtol)
        if res.period is None:
            continue
        last = strobe[-1, :, i]
        for a, cyc in enumerate(cycles):
            if np.min(np.linalg.norm(cyc - last, axis=1)) <= match_rtol * scale:
                labels[i] = a
                counts[a] += 1
                break
        else:
            cycles.append(strobe[-res.period:, :, i].copy())
            counts.append(1)
            periods.append(res.period)
            labels[i] = len(cycles) - 1
    attractors = [Attractor(points=c, period=p, count=n) for c, p, n in zip(cycles, periods, counts)]
    return Basins(theta0=theta0, omega0=omega0, labels=labels.reshape(th.shape), attractors=attractors)
