"""Floquet multipliers of periodic orbits from the period map of any lane set, by central differences.

An integrator without tangent dynamics (an FMI 2 co-simulation FMU) still has a p-period map
P, and its Jacobian at a point of a period-p orbit is the monodromy matrix: column i is
(P(y + d e_i) - P(y - d e_i)) / 2d, error O(d^2). The four perturbed starts of every case
advance as lanes of one batch of the engine (``period_lanes.PeriodEngine``).
"""

from __future__ import annotations

from dataclasses import fields, replace

import numpy as np

from fmu_src.model import PendulumJoint

from ..lyapunov import LyapunovEstimate
from .phase_integration import TWO_PI, batch_shape, broadcast_state

FD_STEP = 1e-6  # central-difference step of the period map, relative to the attractor size


def fd_floquet_exponent(engine, joint: PendulumJoint, y_end: np.ndarray, periods: np.ndarray, scales: np.ndarray,
                        steps_per_period: int) -> LyapunovEstimate:
    """Largest Lyapunov exponent of periodic orbits from the Floquet multipliers of ``engine``'s period map.

    d = FD_STEP times the orbit's size ``scales`` (theta' scaled by w); then ln max|mu| / (p T),
    as ``lyapunov.floquet_exponent``. ``y_end`` (2, *batch) on orbits of ``periods`` (*batch).
    """
    shape = batch_shape(joint)
    if len(shape) > 1:
        raise ValueError("fd_floquet_exponent takes a scalar joint or one axis of cases")
    y = broadcast_state(y_end, shape).reshape(2, -1)
    n = y.shape[1]
    p = np.broadcast_to(np.asarray(periods, dtype=int), shape).reshape(-1)
    w = np.broadcast_to(np.asarray(joint.forcing.frequency, float), shape).reshape(-1)
    size = FD_STEP * np.broadcast_to(scales, shape).reshape(-1)
    d = np.stack([size, size * w])  # (2, n): theta and theta' steps, theta' scaled by w
    e = np.eye(2)[:, :, None]
    starts = np.concatenate([y + e[i] * d[i] * s for i in range(2) for s in (1.0, -1.0)], axis=1)  # (2, 4n)
    ends = np.full_like(starts, np.nan)
    with np.errstate(over="ignore", invalid="ignore"), \
            engine.lanes(_tile_lanes(joint, 4) if shape else joint, starts, steps_per_period) as lanes:
        for k in range(1, int(p.max()) + 1):
            lanes.advance(1, steps_per_period)
            hit = np.tile(p == k, 4)
            ends[:, hit] = lanes.state.reshape(2, -1)[:, hit]
    mu = np.full(n, np.nan)
    for j in range(n):
        plus1, minus1, plus2, minus2 = (ends[:, m * n + j] for m in range(4))
        mat = np.stack([(plus1 - minus1) / (2 * d[0, j]), (plus2 - minus2) / (2 * d[1, j])], axis=1)
        if np.all(np.isfinite(mat)):
            mu[j] = np.max(np.abs(np.linalg.eigvals(mat)))
    exponent = (np.log(mu) / (p * TWO_PI / w)).reshape(shape)
    return LyapunovEstimate(exponent=exponent, spread=np.zeros_like(exponent), converged=np.isfinite(exponent),
                            running=exponent[None], final_state=broadcast_state(y_end, shape))


def _tile_lanes(joint: PendulumJoint, times: int) -> PendulumJoint:
    """The batched joint (one axis of lanes) repeated ``times`` along that axis."""
    def tile(v):
        a = np.asarray(v)
        return np.tile(a, times) if a.ndim else v

    def fields_of(obj):
        return replace(obj, **{f.name: tile(getattr(obj, f.name)) for f in fields(obj)
                               if isinstance(getattr(obj, f.name), (np.ndarray,))})

    return replace(fields_of(joint), torque=fields_of(joint.torque), gravity=fields_of(joint.gravity),
                   forcing=fields_of(joint.forcing))
