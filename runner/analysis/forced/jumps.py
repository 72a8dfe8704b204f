"""A sweep's jump located past its frequency grid: bisection in w with the state carried along the branch.

A sweep on a grid only knows that its branch ends between the last frequency where it was on
the branch and the next one, where it has jumped. ``refine_jump`` halves that bracket: at the
midpoint it starts from the branch's orbit at the near end of the bracket (the state carried,
as a slow sweep would) and closes the orbit there by Newton shooting on the RK4 stroboscopic
map. If a stable orbit next to the carried one exists, the branch goes on and the near end
moves up to the midpoint (its orbit is carried on); otherwise the far end moves. The step
between carried orbits halves each time, so the state stays next to the branch as it nears
its fold; the bracket converges on the fold of the integrated (RK4) system.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from fmu_src.model import PendulumJoint

from .measures import measure_trajectory
from .phase_integration import integrate_periods
from .poincare import scaled_strobe
from .shooting import SHOOT_REACH, SHOOT_TOL, shoot_orbit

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
                max_steps: int = 40, newton_iterations: int = 12) -> JumpBracket:
    """Bisect [omega_on, omega_off] until it is no wider than ``resolution``.

    ``joint`` is one scalar joint (its forcing frequency is replaced); ``state_on`` the state
    at forcing phase 0 on the branch at omega_on (a sweep's final state there). At each
    midpoint Newton shooting on the RK4 stroboscopic map (the sweep's ``shoot_orbit``) starts
    from the carried orbit: the branch exists there when it converges to a stable orbit within
    ``SHOOT_REACH`` of the amplitude whose amplitude is nearer the branch's than the one jumped
    to. Past the fold there is no orbit near the carried state and Newton does not close one
    (to ``SHOOT_TOL``, which a fold's ghost does not meet), so the far end moves. Shooting
    needs one period per iteration where settling through a fold's ghost would need
    hundreds.
    """
    if not resolution > 0:
        raise ValueError("the jump resolution must be > 0")
    on, off, amp_on = float(omega_on), float(omega_off), float(amplitude_on)
    state = np.asarray(state_on, dtype=float).reshape(2, 1)
    steps = 0
    while abs(off - on) > resolution and steps < max_steps:
        mid = 0.5 * (on + off)
        omega = np.array([mid])
        case = replace(joint, forcing=replace(joint.forcing, frequency=omega))
        size = np.array([max(amp_on, 1e-300)])
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            orbit, converged, multiplier = shoot_orbit(case, state, omega, steps_per_period, SHOOT_TOL, size,
                                                       newton_iterations)
            reach = np.linalg.norm(scaled_strobe((orbit - state)[None], omega)[0], axis=0) / size
            on_branch = bool(converged[0] and multiplier[0] < 1.0 and reach[0] <= SHOOT_REACH)
            if on_branch:
                traj = integrate_periods(case, orbit, 1, steps_per_period)
                amp = float(measure_trajectory(traj, steps_per_period).amplitude[0])
                on_branch = np.isfinite(amp) and abs(amp - amp_on) < abs(amp - amplitude_off)
        if on_branch:
            on, amp_on, state = mid, amp, orbit
        else:
            off = mid
        steps += 1
    return JumpBracket(on=on, off=off, amplitude_on=amp_on, steps=steps)
