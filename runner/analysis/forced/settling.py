"""Integrate a forced response until its transient is over.

Light damping makes plain settling slow (the transient decays as exp(-B t / 2I)). ``settle``
integrates a fixed number of periods or, adaptively, until the extrapolated distance to the
orbit is small, optionally finishing by Newton shooting; each lane of a batch stops at its own
criterion. ``integrate_until_repeating`` keeps every sample and stops once the stroboscopic
points repeat (for kinds that store the whole run).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from fmu_src.model import PendulumJoint

from ...backends.base import DivergenceError
from .phase_integration import TWO_PI, Method, PhaseTrajectory, integrate_periods
from .poincare import scaled_strobe, settle_index, settle_residual
from .shooting import SHOOT_TOL, shoot_step


def settle(case: PendulumJoint, state: np.ndarray, omega: np.ndarray, cap: int, steps_per_period: int,
           method: Method, rtol: float, atol: float, settle_tol: float | None, check_every: int,
           scale: np.ndarray, shoot: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Integrate up to ``cap`` periods (fixed, or until settle_residual < settle_tol); returns state, periods, residual.

    Per lane: a lane that meets its criterion is frozen (its state, periods and residual are
    kept) while the others go on, so each lane ends where it would have ended alone. Its
    result is then the same in any batch: with any number of workers, in any chunk, on resume.

    With ``shoot``, a Newton shooting step (``shoot_orbit``) tries to finish each lane's
    transient, on the carried state first and after each chunk: accepted only where it
    converges to a stable orbit (all Floquet multipliers inside the unit circle) within
    ``SHOOT_REACH`` of the amplitude from the state, so it only shortens a transient towards
    the orbit the state is already next to; a jump to another branch is made by integration.
    """
    lanes = state.shape[1:]
    shooting = shoot and settle_tol is not None and method == "rk4"
    closed = np.zeros(state.shape[1:], dtype=bool)  # lanes whose orbit Newton has closed (shooting only)
    if shooting and np.all(np.isfinite(scale)):  # after the first frequency: the carried state may be close already
        state, closed = shoot_step(case, state, omega, steps_per_period, scale, closed)

    def advance(k: int, active: np.ndarray) -> PhaseTrajectory:
        nonlocal state
        run = integrate_periods(case, state, k, steps_per_period, sample_every=steps_per_period, method=method,
                                rtol=rtol, atol=atol)
        state = np.where(active, run.y[-1], state)  # a frozen lane keeps its state
        return run

    def after_chunk(size: np.ndarray) -> None:
        nonlocal state, closed
        closed |= ~np.all(np.isfinite(state), axis=0)  # escaped lanes stay NaN; nothing to settle
        state, closed = shoot_step(case, state, omega, steps_per_period, size, closed)

    # with shooting only a closed orbit counts: just past a fold the flow lingers by the ghost of the lost orbit,
    # where the stroboscopic steps shrink for a while and the plain estimate would stop too early
    done, resid = settle_lanes(advance, omega, cap, settle_tol, check_every, scale, lanes,
                               closed=(lambda: closed) if shooting else None,
                               after_chunk=after_chunk if shooting else None)
    if shooting:
        resid = np.where(closed, SHOOT_TOL, resid)
    return state, done, resid


def settle_lanes(advance: Callable[[int, np.ndarray], PhaseTrajectory], omega: np.ndarray, cap: int,
                 settle_tol: float | None, check_every: int, scale: np.ndarray, lanes: tuple[int, ...],
                 closed: Callable[[], np.ndarray] | None = None,
                 after_chunk: Callable[[np.ndarray], None] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The settling loop of any lane set (native RK4 or an FMU's lanes): returns (periods, residual) per lane.

    ``advance(k, active)`` integrates k whole periods of the ``active`` lanes (the others keep their
    state) and returns the stroboscopic samples of every lane; a lane stops when its residual is
    below ``settle_tol`` (or, with ``closed``, when ``closed()`` says so), or at ``cap`` periods.
    ``after_chunk(size)`` runs after each chunk (Newton shooting on the native lanes).
    """
    chunk = cap if settle_tol is None else max(3, int(check_every))
    done, resid = np.zeros(lanes, dtype=int), np.full(lanes, np.inf)  # a frozen lane's done stops growing

    def settled() -> np.ndarray:
        if closed is not None:
            return closed()
        return resid <= settle_tol if settle_tol is not None else np.zeros(lanes, dtype=bool)

    while done.max() < cap and np.any(active := ~settled()):  # the lanes still active have done the most
        k = min(chunk, cap - int(done.max()))
        run = advance(k, active)
        done = done + k * active
        size = np.where(np.isfinite(scale), scale, np.linalg.norm(scaled_strobe(run.y[-1:], omega)[0], axis=0))
        size = np.maximum(size, 1e-300)
        if run.y.shape[0] >= 3:
            resid = np.where(active, settle_residual(run.y, omega, size), resid)
        if after_chunk is not None:
            after_chunk(size)
    return done, resid


def integrate_until_repeating(joint: PendulumJoint, y0: np.ndarray, steps_per_period: int, measure_periods: int,
                              transient_periods: int | None, chunk_periods: int, max_periods: int, settle_tol: float,
                              method: Method = "rk4", rtol: float = 1e-12, atol: float = 1e-12,
                              escape: float = 1e3) -> tuple[np.ndarray, np.ndarray, int, bool]:
    """Whole periods of one case from y0 at phase 0, every sample kept; returns (tau, y (n, 2), transient, settled).

    With ``transient_periods`` the run is that many periods plus ``measure_periods``. Otherwise
    it goes on in chunks of ``chunk_periods`` until the stroboscopic points repeat
    (``settle_index`` to ``settle_tol`` times the response range) with ``measure_periods`` after
    that, at most ``max_periods``: not settled by then, the last periods are measured and
    ``settled`` is False. |theta| beyond ``escape`` (or a non-finite state) raises DivergenceError.
    """
    spp, taus, ys, strobes = steps_per_period, [], [], []
    state, done = np.asarray(y0, dtype=float), 0
    needed = (transient_periods or 0) + measure_periods
    lo = hi = None  # running extremes of the state, so each chunk costs its own length, not the run's
    while True:
        n = chunk_periods if transient_periods is None else needed - done
        n = max(1, min(n, max_periods - done))
        traj = integrate_periods(joint, state, n, spp, method=method, rtol=rtol, atol=atol, tau0=TWO_PI * done)
        if not np.all(np.isfinite(traj.y)) or np.max(np.abs(traj.y[:, 0])) > escape:
            raise DivergenceError(f"the integration left |theta| <= {escape:g} rad within {done + n} periods")
        taus.append(traj.tau if not taus else traj.tau[1:])
        ys.append(traj.y if not ys else traj.y[1:])
        strobes.append(ys[-1][::spp] if len(ys) == 1 else traj.y[spp::spp])
        done, state = done + n, traj.y[-1]
        lo = np.min(traj.y, axis=0) if lo is None else np.minimum(lo, np.min(traj.y, axis=0))
        hi = np.max(traj.y, axis=0) if hi is None else np.maximum(hi, np.max(traj.y, axis=0))
        if transient_periods is not None:
            if done >= needed:
                return np.concatenate(taus), np.concatenate(ys), transient_periods, True
            continue
        strobe = np.concatenate(strobes)
        idx = settle_index(strobe, settle_tol * float(np.max(hi - lo) or 1.0))
        if idx is not None and done - idx >= measure_periods:
            return np.concatenate(taus), np.concatenate(ys), idx, True
        if done >= max_periods:  # not settled: measure the last periods anyway, and say so
            return np.concatenate(taus), np.concatenate(ys), done - measure_periods, False
