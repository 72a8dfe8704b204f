"""Largest Lyapunov exponent of a forced PendulumJoint by its variational equation.

The trajectory and one tangent vector advance together (batched RK4 in the forcing
phase, runner.analysis.forced); the tangent vector is renormalised once per forcing
period and the logarithms of its growth are summed (Benettin et al. 1980). The
exponent's convergence is judged from the running estimate at the ends of the last
windows: "converged" when their spread is below ``atol + rtol |lambda|``. A case is
chaotic only if the exponent is positive *and* converged (``is_chaotic``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fmu_src.model import PendulumJoint

from .forced.phase_integration import (TWO_PI, batch_shape, broadcast_state, forcing_frequency, phase_time_rhs,
                                      rk4_phase_steps)
from .forced.variational import monodromy_rhs, variational_rhs


@dataclass(frozen=True)
class LyapunovEstimate:
    """Largest Lyapunov exponent [1/s] with its convergence record (batch shape trailing)."""

    exponent: np.ndarray
    spread: np.ndarray  # max - min of the running estimate at the last window ends
    converged: np.ndarray
    running: np.ndarray  # running estimate after each forcing period, shape (n_periods, *batch)
    final_state: np.ndarray

    @property
    def is_chaotic(self) -> np.ndarray:
        return (self.exponent > 0) & self.converged


def largest_lyapunov(joint: PendulumJoint, y0: np.ndarray, transient_periods: int = 200, periods: int = 2000,
                     steps_per_period: int = 128, windows: int = 5, rtol: float = 0.05,
                     atol: float = 2e-3) -> LyapunovEstimate:
    """Largest Lyapunov exponent after discarding ``transient_periods``, from ``periods`` more.

    Convergence is read from the running estimate at ``windows`` equally spaced window
    ends across the second half of the run. The thresholds are in 1/s; atol covers
    exponents near zero (a marginal case does not "converge" to a sign).
    """
    omega = forcing_frequency(joint)
    shape = batch_shape(joint)
    y = broadcast_state(y0, shape)
    h = TWO_PI / steps_per_period
    base_rhs = phase_time_rhs(joint.rhs, omega)
    y = rk4_phase_steps(base_rhs, y, transient_periods * steps_per_period, h)
    z = np.concatenate([y, np.ones((1,) + y.shape[1:]), np.zeros((1,) + y.shape[1:])], axis=0)
    z[2:] /= np.linalg.norm(z[2:], axis=0)
    rhs = phase_time_rhs(variational_rhs(joint), omega)
    logs = np.zeros((periods,) + y.shape[1:])
    for p in range(periods):
        z = rk4_phase_steps(rhs, z, steps_per_period, h, p * steps_per_period)
        norm = np.linalg.norm(z[2:], axis=0)
        logs[p] = np.log(norm)
        z[2:] /= norm
    period = TWO_PI / omega
    elapsed = (np.arange(1, periods + 1)).reshape((periods,) + (1,) * len(shape)) * period
    running = np.cumsum(logs, axis=0) / elapsed
    ends = np.unique(np.linspace(periods // 2, periods, windows + 1).astype(int))[1:] - 1
    tail = running[ends]
    spread = np.ptp(tail, axis=0)
    exponent = running[-1]
    return LyapunovEstimate(exponent=exponent, spread=spread, converged=spread <= atol + rtol * np.abs(exponent),
                            running=running, final_state=z[:2])


def floquet_exponent(joint: PendulumJoint, y0: np.ndarray, periods: np.ndarray, steps_per_period: int = 128
                     ) -> LyapunovEstimate:
    """Largest Lyapunov exponent of periodic orbits from their Floquet multipliers.

    ``y0`` (2, *batch) lies on an orbit of ``periods`` (*batch, integer) forcing periods;
    the monodromy matrix over that many periods has eigenvalues mu, and the largest
    exponent is ln max|mu| / (p T). Exact for a periodic orbit up to the integration
    error, so it is reported as converged (spread 0); cheaper than the running average.
    """
    omega = forcing_frequency(joint)
    shape = batch_shape(joint)
    y = broadcast_state(y0, shape)
    p = np.broadcast_to(np.asarray(periods, dtype=int), y.shape[1:])
    h = TWO_PI / steps_per_period
    z = np.concatenate([y, np.ones((1,) + y.shape[1:]), np.zeros((2,) + y.shape[1:]), np.ones((1,) + y.shape[1:])])
    rhs = phase_time_rhs(monodromy_rhs(joint), omega)
    mono = np.empty((2, 2) + y.shape[1:])
    for n in range(1, int(p.max()) + 1):
        z = rk4_phase_steps(rhs, z, steps_per_period, h, (n - 1) * steps_per_period)
        hit = p == n
        mono[..., hit] = z[2:].reshape((2, 2) + y.shape[1:])[..., hit]
    # z[2:4] = X e1 and z[4:6] = X e2, so mono[c, r] = X[r, c]: the transpose, same eigenvalues
    mats = np.moveaxis(mono.reshape(2, 2, -1), -1, 0)
    mu = np.max(np.abs(np.linalg.eigvals(mats)), axis=1).reshape(y.shape[1:])
    period = TWO_PI / np.broadcast_to(omega, y.shape[1:])
    exponent = np.log(mu) / (p * period)
    zero = np.zeros_like(exponent)
    return LyapunovEstimate(exponent=exponent, spread=zero, converged=np.ones_like(exponent, dtype=bool),
                            running=exponent[None], final_state=z[:2])
