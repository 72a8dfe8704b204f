"""Largest Lyapunov exponent of a forced PendulumJoint by its variational equation.

The trajectory and one tangent vector advance together (batched RK4 in the forcing phase:
the compiled tangent kernels of fmu_src.model.compiled_tangent where they cover the joint,
else the numpy variational RK4 of runner.analysis.forced); the tangent vector is renormalised
once per forcing period and the logarithms of its growth are summed (Benettin et al. 1980). The
exponent's convergence is judged from the running estimate at the ends of the last
windows: "converged" when their spread is below ``atol + rtol |lambda|``. A case is
chaotic only if the exponent is positive *and* converged (``is_chaotic``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fmu_src.model import PendulumJoint, compiled_tangent

from ..backends.base import check_deadline
from .forced.phase_integration import (TWO_PI, batch_shape, broadcast_state, forcing_frequency, phase_time_rhs,
                                      rk4_phase_steps, use_kernels)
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
                     atol: float = 2e-3, kernels: bool | None = None) -> LyapunovEstimate:
    """Largest Lyapunov exponent after discarding ``transient_periods``, from ``periods`` more.

    Convergence is read from the running estimate at ``windows`` equally spaced window
    ends across the second half of the run. The thresholds are in 1/s; atol covers
    exponents near zero (a marginal case does not "converge" to a sign). ``kernels``: the
    compiled tangent kernels (``compiled_tangent.lyapunov``, the default where they cover the
    joint) or the numpy variational RK4: one scheme, equal to rounding (``use_kernels``).
    """
    omega = forcing_frequency(joint)
    shape = batch_shape(joint)
    y = broadcast_state(y0, shape)
    if use_kernels(joint, kernels):
        run = compiled_tangent.lyapunov(joint, y, periods, steps_per_period, transient_periods, check=_deadline)
        running, final = run.running, run.state
    else:
        running, final = _numpy_benettin(joint, omega, y, transient_periods, periods, steps_per_period)
    exponent, spread, converged = running_convergence(running, windows, rtol, atol)
    return LyapunovEstimate(exponent=exponent, spread=spread, converged=converged, running=running,
                            final_state=final)


def running_convergence(running: np.ndarray, windows: int = 5, rtol: float = 0.05, atol: float = 2e-3
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(exponent, spread, converged) of a running Benettin estimate (n_periods, ...): the one judgement.

    The spread is max - min of the running estimate at ``windows`` equally spaced window ends
    across the run's second half; converged when it is below ``atol + rtol |exponent|``.
    """
    periods = running.shape[0]
    ends = np.unique(np.linspace(periods // 2, periods, windows + 1).astype(int))[1:] - 1
    spread = np.ptp(running[ends], axis=0)
    exponent = running[-1]
    return exponent, spread, spread <= atol + rtol * np.abs(exponent)


def _deadline(periods_done: int) -> None:
    check_deadline(TWO_PI * periods_done, "forcing phase", "rad")  # between kernel calls


def _numpy_benettin(joint: PendulumJoint, omega: np.ndarray, y: np.ndarray, transient_periods: int, periods: int,
                    steps_per_period: int) -> tuple[np.ndarray, np.ndarray]:
    """Benettin's running estimate (periods, *batch) and the final state by the numpy variational RK4."""
    h = TWO_PI / steps_per_period
    y = rk4_phase_steps(phase_time_rhs(joint.rhs, omega), y, transient_periods * steps_per_period, h)
    z = np.concatenate([y, np.ones((1,) + y.shape[1:]), np.zeros((1,) + y.shape[1:])], axis=0)
    z[2:] /= np.linalg.norm(z[2:], axis=0)
    rhs = phase_time_rhs(variational_rhs(joint), omega)
    logs = np.zeros((periods,) + y.shape[1:])
    for p in range(periods):
        z = rk4_phase_steps(rhs, z, steps_per_period, h, p * steps_per_period)
        norm = np.linalg.norm(z[2:], axis=0)
        logs[p] = np.log(norm)
        z[2:] /= norm
    elapsed = np.arange(1, periods + 1).reshape((periods,) + (1,) * (y.ndim - 1)) * (TWO_PI / omega)
    return np.cumsum(logs, axis=0) / elapsed, z[:2]


def floquet_exponent(joint: PendulumJoint, y0: np.ndarray, periods: np.ndarray, steps_per_period: int = 128,
                     kernels: bool | None = None) -> LyapunovEstimate:
    """Largest Lyapunov exponent of periodic orbits from their Floquet multipliers.

    ``y0`` (2, *batch) lies on an orbit of ``periods`` (*batch, integer) forcing periods;
    the monodromy matrix over that many periods has eigenvalues mu, and the largest
    exponent is ln max|mu| / (p T). Exact for a periodic orbit up to the integration
    error, so it is reported as converged (spread 0); cheaper than the running average.
    ``final_state``: each case's state after its own p periods. ``kernels`` as in
    ``largest_lyapunov``.
    """
    omega = forcing_frequency(joint)
    shape = batch_shape(joint)
    y = broadcast_state(y0, shape)
    p = np.broadcast_to(np.asarray(periods, dtype=int), y.shape[1:])
    if use_kernels(joint, kernels):
        mono = compiled_tangent.monodromy(joint, y, p, steps_per_period)
        mats, final = np.moveaxis(mono.matrix.reshape(2, 2, -1), -1, 0), mono.state
    else:
        mats, final = _numpy_monodromy(joint, omega, y, p, steps_per_period)
    mu = np.max(np.abs(np.linalg.eigvals(mats)), axis=1).reshape(y.shape[1:])
    period = TWO_PI / np.broadcast_to(omega, y.shape[1:])
    exponent = np.log(mu) / (p * period)
    zero = np.zeros_like(exponent)
    return LyapunovEstimate(exponent=exponent, spread=zero, converged=np.ones_like(exponent, dtype=bool),
                            running=exponent[None], final_state=final)


def _numpy_monodromy(joint: PendulumJoint, omega: np.ndarray, y: np.ndarray, p: np.ndarray, steps_per_period: int
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Monodromy matrices (n_cases, 2, 2) over each case's p periods, and the states there, by numpy RK4."""
    h = TWO_PI / steps_per_period
    z = np.concatenate([y, np.ones((1,) + y.shape[1:]), np.zeros((2,) + y.shape[1:]), np.ones((1,) + y.shape[1:])])
    rhs = phase_time_rhs(monodromy_rhs(joint), omega)
    mono = np.empty((2, 2) + y.shape[1:])
    final = np.empty_like(y)
    for n in range(1, int(p.max(initial=0)) + 1):
        z = rk4_phase_steps(rhs, z, steps_per_period, h, (n - 1) * steps_per_period)
        hit = p == n
        mono[..., hit] = z[2:].reshape((2, 2) + y.shape[1:])[..., hit]
        final[:, hit] = z[:2][:, hit]
    # z[2:4] = X e1 and z[4:6] = X e2, so mono[c, r] = X[r, c]: transposed to mats[r, c] = X[r, c]
    return np.swapaxes(np.moveaxis(mono.reshape(2, 2, -1), -1, 0), 1, 2), final
