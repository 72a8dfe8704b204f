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
from . import DEFAULT_RESOLUTION
from .shooting import SHOOT_REACH, SHOOT_TOL, shoot_orbit


@dataclass(frozen=True)
class JumpBracket:
    """The branch exists at ``on`` and not at ``off`` [rad/s]; |on - off| <= the resolution asked for."""

    on: float
    off: float
    amplitude_on: float  # the branch's amplitude at ``on`` [rad]
    steps: int  # bisection steps taken

    @property
    def low(self) -> float:  # NaN when the branch went on to the grid's end
        return min(self.on, self.off) if np.isfinite(self.off) else float("nan")

    @property
    def high(self) -> float:
        return max(self.on, self.off) if np.isfinite(self.off) else float("nan")

    @property
    def middle(self) -> float:
        return 0.5 * (self.on + self.off)


def refine_jump(joint: PendulumJoint, state_on: np.ndarray, omega_on: float, omega_off: float, amplitude_on: float,
                amplitude_off: float, resolution: float = DEFAULT_RESOLUTION, steps_per_period: int = 64,
                max_steps: int = 200, newton_iterations: int = 12, limit: float | None = None,
                max_extend: int = 20) -> JumpBracket:
    """Bisect [omega_on, omega_off] until it is no wider than ``resolution``.

    ``joint`` is one scalar joint (its forcing frequency is replaced); ``state_on`` the state
    at forcing phase 0 on the branch at omega_on (a sweep's final state there). At each
    midpoint Newton shooting on the RK4 stroboscopic map (the sweep's ``shoot_orbit``) starts
    from the carried orbit: the branch exists there when it converges to a stable orbit within
    ``SHOOT_REACH`` of the amplitude whose amplitude is nearer the branch's than the one jumped
    to. Past the fold there is no orbit near the carried state and Newton does not close one
    (to ``SHOOT_TOL``, which a fold's ghost does not meet), so the far end moves. Shooting
    needs one period per iteration where settling through a fold's ghost would need
    hundreds. When the branch still exists at omega_off itself (the sweep left it early: a
    coarse step out of a basin that narrows towards the fold), the bracket moves on by the
    first bracket's width, at most ``max_extend`` times and not past ``limit`` (the grid's
    end: there ``off`` is NaN, no jump inside the grid).
    """
    if not resolution > 0:
        raise ValueError("the jump resolution must be > 0")
    on, off, amp_on = float(omega_on), float(omega_off), float(amplitude_on)
    width = off - on
    edge = float(limit) if limit is not None else on + (max_extend + 1) * width
    state = np.asarray(state_on, dtype=float).reshape(2, 1)
    steps, extended, tested_off = 0, 0, False

    def probe(w: float):
        omega = np.array([w])
        case = replace(joint, forcing=replace(joint.forcing, frequency=omega))
        size = np.array([max(amp_on, 1e-300)])
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            orbit, converged, multiplier = shoot_orbit(case, state, omega, steps_per_period, SHOOT_TOL, size,
                                                       newton_iterations)
            reach = np.linalg.norm(scaled_strobe((orbit - state)[None], omega)[0], axis=0) / size
            if not (converged[0] and multiplier[0] < 1.0 and reach[0] <= SHOOT_REACH):
                return None
            amp = float(measure_trajectory(integrate_periods(case, orbit, 1, steps_per_period),
                                           steps_per_period).amplitude[0])
        near = np.isfinite(amp) and (not np.isfinite(amplitude_off) or abs(amp - amp_on) < abs(amp - amplitude_off))
        return (orbit, amp) if near else None

    while steps < max_steps:
        if abs(off - on) <= resolution:
            # the sweep may have left the branch before its fold (a coarse step out of a narrowing basin): if the
            # branch still exists at the far end, the bracket moves on by the grid step, up to ``limit``
            if tested_off or extended >= max_extend:
                break
            tested_off = True
            found = probe(off)
            steps += 1
            if found is None:
                break
            state, amp_on = found
            on, off, tested_off, extended = off, off + width, False, extended + 1
            if (off - edge) * np.sign(width) > 0:  # not past the grid's end; at it, no jump inside the grid
                if abs(edge - on) <= resolution:
                    off = float("nan")
                    break
                off = edge
            continue
        mid = 0.5 * (on + off)
        found = probe(mid)
        if found is not None:
            on, (state, amp_on) = mid, found
        else:
            # a failed probe far from the carried orbit may only mean Newton's step was too long (past
            # SHOOT_REACH): off counts as tested only when it was probed from within the resolution
            off, tested_off = mid, abs(mid - on) <= resolution
        steps += 1
    return JumpBracket(on=on, off=off, amplitude_on=amp_on, steps=steps)
