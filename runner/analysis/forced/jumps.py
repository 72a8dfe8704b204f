"""A sweep's jump located past its frequency grid: bisection in w with the state carried along the branch.

A sweep on a grid only knows that its branch ends between the last frequency where it was on
the branch and the next one, where it has jumped. ``refine_jump`` halves that bracket: at the
midpoint it starts from the branch's orbit at the near end of the bracket (the state carried,
as a slow sweep would), settles (adaptive, with Newton shooting) and measures. If the response
settles to an amplitude nearer the branch's than the amplitude it jumped to, the branch still
exists there and the near end moves up to the midpoint (its orbit is carried on); otherwise
(it jumped, or was still mid-transient at the period cap: the ghost of the lost orbit) the
far end moves. The step between carried orbits halves each time, so the state stays inside
the branch's basin as the basin narrows towards the fold; the bracket converges on the fold
of the integrated (RK4) system.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from fmu_src.model import PendulumJoint

from .measures import measure_trajectory
from .phase_integration import integrate_periods
from .settling import settle

DEFAULT_RESOLUTION = 1e-3  # rad/s


@dataclass(frozen=True)
class JumpBracket:
    """The branch exists at ``on`` and not at ``off`` [rad/s]; |on - off| <= the resolution asked for."""

    on: float
    off: float
    amplitude_on: float  # the branch's amplitude at ``on`` [rad]
    steps: int  # bisection steps taken

    @property
    def low(self) -> float:
        return min(self.on, self.off)

    @property
    def high(self) -> float:
        return max(self.on, self.off)

    @property
    def middle(self) -> float:
        return 0.5 * (self.on + self.off)


def refine_jump(joint: PendulumJoint, state_on: np.ndarray, omega_on: float, omega_off: float, amplitude_on: float,
                amplitude_off: float, resolution: float = DEFAULT_RESOLUTION, steps_per_period: int = 64,
                settle_periods: int = 200, settle_tol: float = 1e-3, check_every: int = 5,
                measure_periods: int = 4, max_steps: int = 40) -> JumpBracket:
    """Bisect [omega_on, omega_off] until it is no wider than ``resolution``.

    ``joint`` is one scalar joint (its forcing frequency is replaced); ``state_on`` the state
    at forcing phase 0 on the branch at omega_on (a sweep's final state there). The settling
    is that of the sweep (``settle`` with shooting), so the bracket is the sweep's jump, read
    finer.
    """
    if not resolution > 0:
        raise ValueError("the jump resolution must be > 0")
    on, off, amp_on = float(omega_on), float(omega_off), float(amplitude_on)
    state = np.asarray(state_on, dtype=float).reshape(2, 1)
    steps = 0
    while abs(off - on) > resolution and steps < max_steps:
        mid = 0.5 * (on + off)
        case = replace(joint, forcing=replace(joint.forcing, frequency=np.array([mid])))
        omega = np.array([mid])
        with np.errstate(over="ignore", invalid="ignore"):
            settled_state, _, resid = settle(case, state, omega, settle_periods, steps_per_period, "rk4", 1e-12,
                                             1e-12, settle_tol, check_every, np.array([amp_on]), shoot=True)
            traj = integrate_periods(case, settled_state, measure_periods, steps_per_period)
        amp = float(measure_trajectory(traj, steps_per_period).amplitude[0])
        on_branch = bool(resid[0] <= settle_tol) and np.isfinite(amp) and abs(amp - amp_on) < abs(amp - amplitude_off)
        if on_branch:
            on, amp_on, state = mid, amp, traj.y[-1]
        else:
            off = mid
        steps += 1
    return JumpBracket(on=on, off=off, amplitude_on=amp_on, steps=steps)
