"""Whole forcing periods of a batch of lanes, on any integrator: the one interface the forced loops run on.

The frequency and amplitude sweeps, the forced run (transient, window, period, exponent) and
the basin map are written once against ``PeriodEngine`` / ``PeriodLanes``; the native batched
RK4 (``NativeEngine``, here) and the joint FMU (``fmu_periods.FmuEngine``) implement them. A
lane set holds the state of every case of a (batched) joint and advances it whole forcing
periods at a time; ``set_state`` starts lanes again from given states (the FMU re-initialises
only the lanes that changed). What needs the tangent dynamics (Newton shooting while settling,
the running Benettin exponent) is the engine's to give or to refuse: ``tangent`` says which.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from fmu_src.model import PendulumJoint

from ..lyapunov import LyapunovEstimate, floquet_exponent, largest_lyapunov
from .phase_integration import Method, PhaseTrajectory, batch_shape, broadcast_state, integrate_periods
from .settling import settle


class PeriodLanes(Protocol):
    """The cases of one (batched) forced joint, advanced whole forcing periods at a time."""

    steps_per_period: int

    @property
    def state(self) -> np.ndarray:
        """The current (theta, theta') of every lane, shape (2, *batch)."""

    def set_state(self, y: np.ndarray) -> None:
        """Go on from ``y`` (2, *batch) at the current forcing phase."""

    def advance(self, n_periods: int, sample_every: int = 1, tau0: float = 0.0) -> PhaseTrajectory:
        """``n_periods`` periods of every lane, sampled every ``sample_every`` steps (``integrate_periods``'
        output); the samples' phase counts from ``tau0`` (a multiple of 2 pi: the forcing phase is the same)."""

    def settle(self, omega: np.ndarray, cap: int, settle_tol: float | None, check_every: int, scale: np.ndarray,
               shoot: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """``settling.settle`` on the lanes: periods integrated and the residual left, per lane."""

    def __enter__(self) -> "PeriodLanes": ...

    def __exit__(self, *exc) -> None: ...


class PeriodEngine(Protocol):
    """Makes lane sets and the largest Lyapunov exponent of settled lanes."""

    tangent: bool  # gives the tangent dynamics: Newton shooting and the running (Benettin) exponent

    def lanes(self, joint: PendulumJoint, y0: np.ndarray, steps_per_period: int,
              escape: float = np.inf) -> PeriodLanes:
        """The cases of ``joint`` from ``y0`` at phase 0; |theta| past ``escape`` may stop a lane (NaN)."""

    def exponent(self, joint: PendulumJoint, y_end: np.ndarray, periods: list[int | None], scales: np.ndarray,
                 steps_per_period: int, lyapunov_periods: int | None,
                 floquet_for_periodic: bool) -> tuple[LyapunovEstimate | None, str]:
        """The exponent of every case from ``y_end`` (2, *batch) and how it was found ("none": not given)."""


@dataclass
class NativeLanes:
    """Lanes of the native batched integrator (``integrate_periods``): the state is an array."""

    joint: PendulumJoint
    y: np.ndarray
    steps_per_period: int
    method: Method = "rk4"
    rtol: float = 1e-12
    atol: float = 1e-12

    @property
    def state(self) -> np.ndarray:
        return self.y

    def set_state(self, y: np.ndarray) -> None:
        self.y = y

    def advance(self, n_periods: int, sample_every: int = 1, tau0: float = 0.0) -> PhaseTrajectory:
        run = integrate_periods(self.joint, self.y, n_periods, self.steps_per_period, sample_every=sample_every,
                                method=self.method, rtol=self.rtol, atol=self.atol, tau0=tau0)
        self.y = run.y[-1]
        return run

    def settle(self, omega: np.ndarray, cap: int, settle_tol: float | None, check_every: int, scale: np.ndarray,
               shoot: bool = False) -> tuple[np.ndarray, np.ndarray]:
        self.y, done, resid = settle(self.joint, self.y, omega, cap, self.steps_per_period, self.method, self.rtol,
                                     self.atol, settle_tol, check_every, scale, shoot)
        return done, resid

    def __enter__(self) -> "NativeLanes":
        return self

    def __exit__(self, *exc) -> None:
        return None


@dataclass(frozen=True)
class NativeEngine:
    """The native batched RK4 in forcing phase (or DOP853 per case, for references)."""

    method: Method = "rk4"
    rtol: float = 1e-12  # DOP853 only
    atol: float = 1e-12
    tangent: bool = True

    def lanes(self, joint: PendulumJoint, y0: np.ndarray, steps_per_period: int,
              escape: float = np.inf) -> NativeLanes:
        """Every lane runs on (``escape`` is judged by the caller: a native lane's numbers stay numbers)."""
        return NativeLanes(joint, broadcast_state(y0, batch_shape(joint)), int(steps_per_period), self.method,
                           self.rtol, self.atol)

    def exponent(self, joint: PendulumJoint, y_end: np.ndarray, periods: list[int | None], scales: np.ndarray,
                 steps_per_period: int, lyapunov_periods: int | None,
                 floquet_for_periodic: bool) -> tuple[LyapunovEstimate | None, str]:
        """Floquet multipliers of the monodromy when every case is periodic (exact, a few periods), else the
        running Benettin estimate over ``lyapunov_periods``; none when that is 0 or None."""
        if not lyapunov_periods:
            return None, "none"
        if all(periods) and floquet_for_periodic:
            found = np.array(periods).reshape(y_end.shape[1:])
            return floquet_exponent(joint, y_end, found, steps_per_period), "floquet"
        with np.errstate(over="ignore", invalid="ignore"):
            return largest_lyapunov(joint, y_end, transient_periods=0, periods=lyapunov_periods,
                                    steps_per_period=steps_per_period), "benettin"


RK4 = NativeEngine()


def engine_for(backend: str | None) -> PeriodEngine:
    """The engine of a backend name: the native RK4 for None or "native", the FMU's for "fmu" and "fmu_py"."""
    if backend in (None, "native"):
        return RK4
    from .fmu_periods import FmuEngine, fmu_of

    return FmuEngine(fmu_of(backend))
