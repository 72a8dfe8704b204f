"""Newton shooting on the stroboscopic map: the period-1 orbit next to a state, with its Floquet multipliers.

Used by adaptive settling to finish a transient where that is safe: only a stable orbit, only
within SHOOT_REACH of the amplitude from the state (a jump to another branch is left to
integration), closed to SHOOT_TOL (quadratic convergence tells a fixed point from a fold's ghost).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from fmu_src.model import PendulumJoint, compiled_tangent

from ...backends.base import check_deadline
from .phase_integration import TWO_PI, phase_time_rhs, rk4_phase_steps, use_kernels
from .poincare import scaled_strobe
from .variational import monodromy_rhs

SHOOT_REACH = 0.25  # largest Newton correction accepted, relative to the amplitude (stable orbits only)
# Newton must close the orbit to this (relative): a true fixed point gets there quadratically, while just past a
# fold the map keeps a "ghost" where |Phi(P) - P| is small but not zero, which a loose tolerance would accept
SHOOT_TOL = 1e-8


def shoot_orbit(joint: PendulumJoint, state: np.ndarray, omega: np.ndarray, steps_per_period: int, tol: float,
                scale: np.ndarray, max_iter: int = 6, kernels: bool | None = None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Newton on the stroboscopic map P -> Phi(P) from ``state``: the period-1 orbit nearest it, per lane.

    Each iteration integrates one period of the joint with its fundamental matrix (the
    RK4 variational step is the exact Jacobian of the RK4 map, so Newton converges
    quadratically to the map's fixed point). Returns (P, converged, max |Floquet
    multiplier|); a lane converged when |Phi(P) - P| (scaled strobe norm) <= tol * scale.
    ``kernels``: the compiled tangent kernels or the numpy variational RK4 (``period_map``).
    """
    p = np.array(state, dtype=float, copy=True)
    lanes = p.shape[1:]
    advance = period_map(joint, omega, steps_per_period, kernels)
    converged = np.zeros(lanes, dtype=bool)
    mats = ok = None
    for _ in range(max_iter):
        end, mats = advance(p)
        f = end - p
        ok = np.all(np.isfinite(mats), axis=(1, 2))
        err = np.linalg.norm(scaled_strobe(f[None], omega)[0], axis=0) / scale
        converged = err <= tol
        if np.all(converged | ~np.isfinite(err)):
            break
        jac = np.where(ok[:, None, None], mats - np.eye(2), np.eye(2))
        step = np.linalg.solve(jac, -np.where(ok, f.reshape(2, -1), 0.0).T[..., None])[..., 0].T.reshape(p.shape)
        p = np.where(converged, p, p + step)
    if mats is None:
        return p, converged, np.full(lanes, np.inf)
    # the multipliers of the last iteration's matrices only: those are the ones returned (eigvals of a stack
    # of 2x2 matrices cost as much as the period's kernel call, so not once per iteration)
    with np.errstate(invalid="ignore"):
        mult = np.where(ok, np.max(np.abs(np.linalg.eigvals(np.where(ok[:, None, None], mats, 0.0))), axis=1),
                        np.inf).reshape(lanes)
    return p, converged, mult


def period_map(joint: PendulumJoint, omega: np.ndarray, steps_per_period: int, kernels: bool | None = None
               ) -> Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """p (2, *lanes) -> (Phi(p) (2, *lanes), its Jacobian (n_lanes, 2, 2)) over one forcing period of RK4.

    Compiled (``compiled_tangent.monodromy``) where the kernels cover the joint, else the numpy
    variational RK4; the two implement one RK4 map and agree to rounding (``use_kernels``).
    """
    if use_kernels(joint, kernels):
        def advance(p):
            check_deadline(0.0, "forcing phase", "rad")  # the case's time limit, once per period
            mono = _monodromy_map(joint, p.shape[1:], steps_per_period)(p)
            return mono.state.reshape(p.shape), np.moveaxis(mono.matrix.reshape(2, 2, -1), -1, 0)

        return advance
    rhs = phase_time_rhs(monodromy_rhs(joint), omega)
    h = TWO_PI / steps_per_period

    def advance(p):
        lanes = p.shape[1:]
        ones, zeros = np.ones((1,) + lanes), np.zeros((1,) + lanes)
        z = rk4_phase_steps(rhs, np.concatenate([p, ones, zeros, zeros, ones]), steps_per_period, h)
        m = np.stack([z[2:4], z[4:6]], axis=1)  # m[r, c] = X[r, c]: columns X e1, X e2
        return z[:2], np.moveaxis(m.reshape(2, 2, -1), -1, 0)

    return advance


_MAPS: dict[tuple[int, tuple[int, ...], int], tuple[PendulumJoint, Callable]] = {}
_MAPS_KEPT = 16  # a sweep shoots on a few joints (its branches' lane sets) many times each


def _monodromy_map(joint: PendulumJoint, lanes: tuple[int, ...], steps_per_period: int) -> Callable:
    """``compiled_tangent.monodromy_map`` of this very joint object, prepared once: a sweep's settling calls
    ``shoot_orbit`` hundreds of times on the same joint and lanes, and the preparation (parameter, coefficient
    and forcing tables) cost about a third of a one-lane period. Keyed by identity (the joint is a frozen
    dataclass, kept alive by the entry so its id is not reused); the map is stateless: the same numbers."""
    key = (id(joint), tuple(lanes), int(steps_per_period))
    entry = _MAPS.get(key)
    if entry is None or entry[0] is not joint:
        if len(_MAPS) >= _MAPS_KEPT:
            _MAPS.clear()
        entry = _MAPS[key] = (joint, compiled_tangent.monodromy_map(joint, tuple(lanes), steps_per_period))
    return entry[1]


def shoot_step(case: PendulumJoint, state: np.ndarray, omega: np.ndarray, steps_per_period: int, size: np.ndarray,
               closed: np.ndarray, kernels: bool | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Replace each open lane's state by its Newton orbit where that is stable and within SHOOT_REACH of it."""
    orbit, conv, mult = shoot_orbit(case, state, omega, steps_per_period, SHOOT_TOL, size, kernels=kernels)
    reach = np.linalg.norm(scaled_strobe((orbit - state)[None], omega)[0], axis=0) / size
    take = ~closed & conv & (mult < 1.0) & (reach <= SHOOT_REACH)
    return np.where(take, orbit, state), closed | take
