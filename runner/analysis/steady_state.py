"""Steady periodic response from time integration of a forced PendulumJoint.

Integration runs in the forcing phase tau = w t (dtau = w dt) so that every case of a
batch has period 2 pi and one step size 2 pi / steps_per_period, even when the cases
are driven at different frequencies: the up and down branches of a frequency sweep,
and several sweeps, advance together through the model core's vectorised ``rk4_step``.
DOP853 (scipy, tight tolerances) is offered for references.

Measurements on a uniform grid over an integer number of forcing periods: stroboscopic
(Poincare) points at tau = 2 pi n, half peak-to-peak amplitude (parabolic refinement of
the sampled extremes), first-harmonic amplitude and phase lag (exact discrete Fourier
projection, equivalent to least squares over whole periods).

Light damping makes plain settling slow (the transient decays as exp(-B t / 2I)); a sweep
can settle adaptively (extrapolated distance to the orbit), finish transients by Newton
shooting on the stroboscopic map (accepted only for a stable orbit close to the state) and
carry the state with a secant predictor (the slow-sweep limit).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable, Literal

import numpy as np
from scipy.integrate import solve_ivp

from fmu_src.model import PendulumJoint, compiled, rk4_step

Method = Literal["rk4", "dop853"]
TWO_PI = 2.0 * np.pi


# --------------------------------------------------------------------------- integration

def batch_shape(joint: PendulumJoint) -> tuple[int, ...]:
    """Shape of the case batch implied by the joint's (possibly array-valued) parameters."""
    probe = (joint.forcing.value(0.0) + joint.torque.torque(0.0) + joint.gravity.torque(0.0) + joint.damping
             + np.asarray(joint.forcing.frequency)) / joint.inertia
    return tuple(np.shape(probe))


def forcing_frequency(joint: PendulumJoint) -> np.ndarray:
    freq = np.asarray(joint.forcing.frequency, dtype=float)
    if np.any(freq <= 0):
        raise ValueError("a periodic steady state needs a forcing frequency > 0")
    return freq


def phase_time_rhs(rhs: Callable[[np.ndarray, np.ndarray], np.ndarray], omega: np.ndarray) -> Callable:
    """d y / d tau = rhs(tau / w, y) / w: the same ODE in the forcing phase tau = w t."""
    return lambda tau, y: rhs(tau / omega, y) / omega


@dataclass(frozen=True)
class Trajectory:
    """Samples y[k] (shape (n, n_state, *batch)) at forcing phases tau[k]; t = tau / omega."""

    tau: np.ndarray
    omega: np.ndarray
    y: np.ndarray

    @property
    def t(self) -> np.ndarray:
        extra = (None,) * np.ndim(self.omega)
        return self.tau[(slice(None),) + extra] / self.omega


def integrate_periods(joint: PendulumJoint, y0: np.ndarray, n_periods: int, steps_per_period: int = 128,
                      sample_every: int = 1, method: Method = "rk4", rtol: float = 1e-12,
                      atol: float = 1e-12, tau0: float = 0.0) -> Trajectory:
    """Integrate whole forcing periods from y0 at phase tau0 (a multiple of 2 pi keeps the phase).

    ``sample_every`` = steps_per_period records only stroboscopic points. RK4 takes
    steps of 2 pi / steps_per_period in tau (T / steps_per_period in t); DOP853 is
    evaluated on the same grid, integrating each case of the batch on its own.
    """
    omega = forcing_frequency(joint)
    shape = batch_shape(joint)
    y = _broadcast_state(y0, shape)
    if steps_per_period % sample_every:
        raise ValueError("sample_every must divide steps_per_period")
    n_steps = int(n_periods) * int(steps_per_period)
    h = TWO_PI / steps_per_period
    n_out = n_steps // sample_every + 1
    tau = tau0 + h * sample_every * np.arange(n_out)
    if method == "rk4":
        # one scheme, two implementations in the model core: compiled (numpy when numba is missing)
        # for the laws the kernels know, vectorised numpy for any other joint; equal to rounding
        if compiled.supports(joint):
            out = compiled.rk4_forced_periods(joint, y, int(n_periods), int(steps_per_period), sample_every, tau0)
        else:
            out = compiled.numpy_forced_periods(joint, y, n_steps, sample_every, h, tau0)
    elif method == "dop853":
        flat = y.reshape(2, -1)
        res = np.empty((n_out, 2, flat.shape[1]))
        w_all = np.broadcast_to(omega, shape).reshape(-1) if shape else np.array([float(omega)])
        for j in range(flat.shape[1]):
            case = _select_case(joint, shape, j)
            w = w_all[j]
            sol = solve_ivp(lambda t, s: case.rhs(t, s), (tau0 / w, tau[-1] / w), flat[:, j], method="DOP853",
                            t_eval=tau / w, rtol=rtol, atol=atol)
            if not sol.success:
                raise RuntimeError(f"DOP853 failed: {sol.message}")
            res[:, :, j] = sol.y.T
        out = res.reshape((n_out,) + y.shape)
    else:
        raise ValueError(f"unknown method {method!r}; use 'rk4' or 'dop853'")
    return Trajectory(tau=tau, omega=omega, y=out)


def _broadcast_state(y0: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """A state of shape (2,) given for one case is copied to every case of the batch."""
    y0 = np.asarray(y0, dtype=float)
    if y0.ndim == 1:
        y0 = y0.reshape((2,) + (1,) * len(shape))
    return np.array(np.broadcast_to(y0, (2,) + np.broadcast_shapes(y0.shape[1:], shape)))


def _select_case(joint: PendulumJoint, shape: tuple[int, ...], index: int) -> PendulumJoint:
    """The scalar joint of case ``index`` (flat) of a batched joint."""
    if not shape:
        return joint
    idx = np.unravel_index(index, shape)

    def pick(v):
        a = np.asarray(v)
        return float(np.broadcast_to(a, shape)[idx]) if a.ndim else v

    def pick_fields(obj):
        from dataclasses import fields
        return replace(obj, **{f.name: pick(getattr(obj, f.name)) for f in fields(obj)
                               if isinstance(getattr(obj, f.name), (int, float, np.ndarray, np.floating))})

    return replace(pick_fields(joint), torque=pick_fields(joint.torque), gravity=pick_fields(joint.gravity),
                   forcing=pick_fields(joint.forcing))


# --------------------------------------------------------------------------- measurements

def half_peak_to_peak(x: np.ndarray) -> np.ndarray:
    """(max - min) / 2 along axis 0, extremes refined by a parabola through the top three samples.

    Sampling a smooth periodic signal at n points per period misses the true peak by
    O(1/n^2); the parabola brings that to O(1/n^4).
    """
    return 0.5 * (_refined_extreme(x) + _refined_extreme(-x))


def _refined_extreme(x: np.ndarray) -> np.ndarray:
    n = x.shape[0]
    i = np.clip(np.argmax(x, axis=0), 1, n - 2)
    xm = np.take_along_axis(x, (i - 1)[None], 0)[0]
    x0 = np.take_along_axis(x, i[None], 0)[0]
    xp = np.take_along_axis(x, (i + 1)[None], 0)[0]
    denom = xm - 2.0 * x0 + xp
    with np.errstate(invalid="ignore", divide="ignore"):
        peak = np.where(denom < 0, x0 - 0.125 * (xp - xm) ** 2 / denom, x0)
    return np.maximum(peak, np.max(x, axis=0))


def first_harmonic(tau: np.ndarray, x: np.ndarray, forcing_phase: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Amplitude and lag phi of the first harmonic A cos(tau + forcing_phase - phi) of x(tau).

    ``tau`` must span an integer number of periods on a uniform grid (the endpoint
    excluded), which makes the discrete projection exact least squares.
    """
    extra = (slice(None),) + (None,) * (x.ndim - 1)
    arg = (tau + forcing_phase)[extra]
    a = 2.0 * np.mean(x * np.cos(arg), axis=0)
    b = 2.0 * np.mean(x * np.sin(arg), axis=0)
    return np.hypot(a, b), np.arctan2(b, a)


def stroboscopic_indices(n_samples: int, samples_per_period: int) -> np.ndarray:
    return np.arange(0, n_samples, samples_per_period)


def settle_index(points: np.ndarray, tol: float, max_period: int = 1, run: int = 3) -> int | None:
    """First stroboscopic index from which the points repeat with some period q <= max_period.

    ``points`` has shape (n, 2, ...); a point has settled when |P[m] - P[m - q]| <= tol
    for ``run`` consecutive m (all batch members). Returns None if it never settles.
    """
    n = points.shape[0]
    for q in range(1, max_period + 1):
        if n <= q + run:
            continue
        d = np.linalg.norm(points[q:] - points[:-q], axis=1)
        d = d.reshape(d.shape[0], -1).max(axis=1)
        ok = d <= tol
        # earliest index after which every remaining difference is below tol
        bad = np.nonzero(~ok)[0]
        start = 0 if bad.size == 0 else bad[-1] + 1
        if ok.size - start >= run:
            return int(start)
    return None


@dataclass(frozen=True)
class SteadyState:
    """Steady-state measures of one (or a batch of) response(s)."""

    amplitude: np.ndarray  # half peak-to-peak of theta [rad]
    first_harmonic: np.ndarray  # amplitude of the first harmonic [rad]
    phase: np.ndarray  # lag of the first harmonic behind the forcing [rad]
    mean: np.ndarray  # mean of theta over the measured periods [rad]
    strobe: np.ndarray  # stroboscopic points (n, 2, ...) over the measured periods
    transient_periods: int  # periods discarded
    settled: bool  # False if the transient was not detected to end (measured on the last half)
    n_periods: int  # periods measured


def steady_state(t: np.ndarray, theta: np.ndarray, theta_dot: np.ndarray, period: float,
                 transient: float | None = None, settle_tol: float = 1e-6, max_period: int = 1,
                 forcing_phase: float = 0.0) -> SteadyState:
    """Measure the steady state of a uniformly sampled response to forcing cos(2 pi t / period + phase).

    ``t`` must start at a forcing-phase zero and hold an integer number of samples per
    period. ``transient`` [s] is discarded (rounded up to whole periods); if None, the
    transient ends where successive stroboscopic points repeat (period <= max_period)
    to ``settle_tol`` times the response range. Trailing axes of theta are a batch.
    """
    t = np.asarray(t, dtype=float)
    dt = t[1] - t[0]
    spp_f = period / dt
    spp = int(round(spp_f))
    if abs(spp_f - spp) > 1e-6 * spp or not np.allclose(np.diff(t), dt, rtol=1e-9, atol=1e-12 * abs(t[-1])):
        raise ValueError("steady_state needs a uniform grid with an integer number of samples per period")
    y = np.stack([np.asarray(theta, dtype=float), np.asarray(theta_dot, dtype=float)], axis=1)
    strobe = y[::spp]
    n_per = strobe.shape[0] - 1
    settled = True
    if transient is not None:
        skip = int(np.ceil(transient / period - 1e-9))
    else:
        scale = float(np.max(np.ptp(y, axis=0))) or 1.0
        idx = settle_index(strobe, settle_tol * scale, max_period)
        if idx is None:
            skip, settled = n_per // 2, False
        else:
            skip = idx
    if skip >= n_per:
        raise ValueError(f"no whole period left after a transient of {skip} periods (have {n_per})")
    seg = y[skip * spp: n_per * spp]
    tau = TWO_PI * np.arange(seg.shape[0]) / spp
    amp1, ph = first_harmonic(tau, seg[:, 0], forcing_phase)
    return SteadyState(amplitude=half_peak_to_peak(y[skip * spp: n_per * spp + 1, 0]), first_harmonic=amp1,
                       phase=ph, mean=np.mean(seg[:, 0], axis=0), strobe=strobe[skip:],
                       transient_periods=skip, settled=settled, n_periods=n_per - skip)


def measure_trajectory(traj: Trajectory, steps_per_period: int, forcing_phase: float = 0.0) -> SteadyState:
    """Steady-state measures of a whole Trajectory from ``integrate_periods`` (already settled)."""
    y = traj.y
    n_per = (y.shape[0] - 1) // steps_per_period
    seg = y[: n_per * steps_per_period]
    tau = traj.tau[: n_per * steps_per_period] - traj.tau[0]
    amp1, ph = first_harmonic(tau, seg[:, 0], forcing_phase)
    return SteadyState(amplitude=half_peak_to_peak(y[:, 0]), first_harmonic=amp1, phase=ph,
                       mean=np.mean(seg[:, 0], axis=0), strobe=y[::steps_per_period], transient_periods=0,
                       settled=True, n_periods=n_per)


# --------------------------------------------------------------------------- frequency sweep

@dataclass(frozen=True)
class SweepDirection:
    """Measures along one sweep direction, indexed like FrequencySweep.omega (ascending order)."""

    amplitude: np.ndarray  # (n_omega, *batch) half peak-to-peak
    first_harmonic: np.ndarray
    phase: np.ndarray
    final_state: np.ndarray  # state at the end of each frequency's measurement
    residual: np.ndarray  # estimated distance left to the orbit after settling (relative; inf: not contracting)
    strobe_mismatch: np.ndarray  # max |P[k+1] - P[k]| / amplitude over the measured periods (small: period 1)


@dataclass(frozen=True)
class FrequencySweep:
    omega: np.ndarray
    up: SweepDirection
    down: SweepDirection
    # (n_omega, 2, *batch): periods each lane integrated before measuring, per step of the sweep; [:, 0] is
    # the up sweep at omega[i], [:, 1] the down sweep at omega[n - 1 - i] (both directions step together)
    settle_periods: np.ndarray


def scaled_strobe(points: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Stroboscopic points (n, 2, ...) as (theta, theta'/w): both parts in rad, comparable in size."""
    return np.stack([points[:, 0], points[:, 1] / omega], axis=1)


def settle_residual(points: np.ndarray, omega: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """Distance left to a period-1 orbit, extrapolated from the decay of successive stroboscopic steps.

    Near a stable orbit the step d_k = |P[k+1] - P[k]| shrinks geometrically, d_k ~ r^k, so
    the distance left is d r / (1 - r) (a geometric tail). r is read from the first and last
    steps of ``points`` (n >= 3, shape (n, 2, ...)); r >= 1 (not contracting: a period > 1,
    chaos, a slow start) gives inf. Relative to ``scale``; non-finite lanes (escaped) give 0.
    """
    p = scaled_strobe(points, omega)
    d = np.linalg.norm(np.diff(p, axis=0), axis=1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        r = (d[-1] / d[0]) ** (1.0 / max(1, d.shape[0] - 1))
        tail = np.where(r < 1.0, d[-1] * r / (1.0 - r), np.inf)
        tail = np.where(d[-1] == 0.0, 0.0, tail)
        rel = tail / scale
    return np.where(np.isfinite(points[-1]).all(axis=0), rel, 0.0)


def frequency_sweep(joint: PendulumJoint, omegas: np.ndarray, settle_periods: int = 60, measure_periods: int = 10,
                    steps_per_period: int = 64, y0: np.ndarray | None = None, method: Method = "rk4",
                    rtol: float = 1e-11, atol: float = 1e-11,
                    initial_settle_periods: int | None = None, settle_tol: float | None = None,
                    check_every: int = 5, shoot: bool = False, predictor: bool = False) -> FrequencySweep:
    """Quasi-static sweep up and down through ``omegas``, the state carried from one frequency to the next.

    At each frequency: settle, then measure ``measure_periods``. Settling is either a fixed
    ``settle_periods`` or, with ``settle_tol``, adaptive: chunks of ``check_every`` periods
    until the extrapolated distance to the orbit (``settle_residual``, relative to the
    amplitude) is below ``settle_tol``, at most ``settle_periods``; each lane stops at its own
    criterion (see ``_settle``), so a case's sweep does not depend on its batch. Light
    damping makes the fixed rule either slow or unconverged near resonance; the adaptive
    one spends the periods where the transient needs them; ``shoot`` (RK4, adaptive only)
    finishes transients by Newton shooting where that is safe (see ``_settle``). With
    ``predictor`` the carried stroboscopic state is first moved along the branch by the
    secant of the last two frequencies (where that step is below ``PREDICTOR_REACH`` of the
    amplitude, i.e. not across a jump): a frequency step then perturbs the orbit by O(dw^2)
    instead of O(dw), which is the slow continuous sweep's limit; without it a coarse step
    can knock the state off a branch whose basin narrows towards its fold, before the fold.
    ``initial_settle_periods``
    (default ``settle_periods``) bounds the first frequency, where the start from y0 (rest)
    has the longest transient. With RK4 the up and down sweeps (and every case of a batched
    joint) form one batch of shape (2, *batch). Results are on ascending omega for both
    directions; a lane that escapes (non-finite state) stays NaN.
    """
    omegas = np.sort(np.asarray(omegas, dtype=float))
    shape = batch_shape(joint)
    full = (2,) + shape
    state = _broadcast_state(np.zeros(2) if y0 is None else y0, full)
    n = omegas.size
    amp = np.empty((n,) + full)
    amp1, ph, resid, mism = (np.empty_like(amp) for _ in range(4))
    finals = np.empty((n, 2) + full)
    used = np.zeros((n,) + full, dtype=int)
    scale = np.full(full, np.nan)
    phase0 = float(np.asarray(joint.forcing.phase).flat[0])
    previous = None
    for i in range(n):
        pair = np.array([omegas[i], omegas[n - 1 - i]]).reshape((2,) + (1,) * len(shape))
        case = replace(joint, forcing=replace(joint.forcing, frequency=pair))
        cap = initial_settle_periods if (i == 0 and initial_settle_periods is not None) else settle_periods
        carried = state
        if predictor and previous is not None:
            state = _predict(previous, state, pair, scale)
        with np.errstate(over="ignore", invalid="ignore"):
            state, used[i], resid[i] = _settle(case, state, pair, cap, steps_per_period, method, rtol, atol,
                                               settle_tol, check_every, scale, shoot)
            traj = integrate_periods(case, state, measure_periods, steps_per_period, method=method,
                                     rtol=rtol, atol=atol)
            m = measure_trajectory(traj, steps_per_period, phase0)
            strobe = scaled_strobe(m.strobe, pair)
            size = np.where(m.amplitude > 0, m.amplitude, 1.0)
            mism[i] = np.max(np.linalg.norm(np.diff(strobe, axis=0), axis=1), axis=0) / size
        previous, state = carried, traj.y[-1]
        scale = np.where(np.isfinite(m.amplitude) & (m.amplitude > 0), m.amplitude, 1.0)
        amp[i], amp1[i], ph[i], finals[i] = m.amplitude, m.first_harmonic, m.phase, state
    down = slice(None, None, -1)
    return FrequencySweep(
        omega=omegas,
        up=SweepDirection(amp[:, 0], amp1[:, 0], ph[:, 0], finals[:, :, 0], resid[:, 0], mism[:, 0]),
        down=SweepDirection(amp[down, 1], amp1[down, 1], ph[down, 1], finals[down, :, 1], resid[down, 1],
                            mism[down, 1]),
        settle_periods=used,
    )


PREDICTOR_REACH = 0.25  # largest secant step applied, relative to the amplitude


def _predict(previous: np.ndarray, state: np.ndarray, omega: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """state + (state - previous) where that secant step is small against the amplitude (lanes finite)."""
    step = state - previous
    size = np.linalg.norm(scaled_strobe(step[None], omega)[0], axis=0) / scale
    return np.where(np.isfinite(size) & (size <= PREDICTOR_REACH), state + step, state)


def shoot_orbit(joint: PendulumJoint, state: np.ndarray, omega: np.ndarray, steps_per_period: int, tol: float,
                scale: np.ndarray, max_iter: int = 6) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Newton on the stroboscopic map P -> Phi(P) from ``state``: the period-1 orbit nearest it, per lane.

    Each iteration integrates one period of the joint with its fundamental matrix (the
    RK4 variational step is the exact Jacobian of the RK4 map, so Newton converges
    quadratically to the map's fixed point). Returns (P, converged, max |Floquet
    multiplier|); a lane converged when |Phi(P) - P| (scaled strobe norm) <= tol * scale.
    """
    from .lyapunov import monodromy_rhs

    p = np.array(state, dtype=float, copy=True)
    lanes = p.shape[1:]
    rhs = phase_time_rhs(monodromy_rhs(joint), omega)
    h = TWO_PI / steps_per_period
    ones, zeros = np.ones((1,) + lanes), np.zeros((1,) + lanes)
    converged = np.zeros(lanes, dtype=bool)
    mult = np.full(lanes, np.inf)
    for _ in range(max_iter):
        z = np.concatenate([p, ones, zeros, zeros, ones])
        for i in range(steps_per_period):
            z = rk4_step(rhs, i * h, z, h)
        f = z[:2] - p
        m = np.stack([z[2:4], z[4:6]], axis=1)  # m[r, c] = X[r, c]: columns X e1, X e2
        mats = np.moveaxis(m.reshape(2, 2, -1), -1, 0)
        ok = np.all(np.isfinite(mats), axis=(1, 2))
        with np.errstate(invalid="ignore"):
            mult = np.where(ok, np.max(np.abs(np.linalg.eigvals(np.where(ok[:, None, None], mats, 0.0))), axis=1),
                            np.inf).reshape(lanes)
        err = np.linalg.norm(scaled_strobe(f[None], omega)[0], axis=0) / scale
        converged = err <= tol
        if np.all(converged | ~np.isfinite(err)):
            break
        jac = np.where(ok[:, None, None], mats - np.eye(2), np.eye(2))
        step = np.linalg.solve(jac, -np.where(ok, f.reshape(2, -1), 0.0).T[..., None])[..., 0].T.reshape(p.shape)
        p = np.where(converged, p, p + step)
    return p, converged, mult


def _settle(case: PendulumJoint, state: np.ndarray, omega: np.ndarray, cap: int, steps_per_period: int,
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
    chunk = cap if settle_tol is None else max(3, int(check_every))
    lanes = state.shape[1:]
    done, resid = np.zeros(lanes, dtype=int), np.full(lanes, np.inf)  # a frozen lane's done stops growing
    shooting = shoot and settle_tol is not None and method == "rk4"
    closed = np.zeros(state.shape[1:], dtype=bool)  # lanes whose orbit Newton has closed (shooting only)
    if shooting and np.all(np.isfinite(scale)):  # after the first frequency: the carried state may be close already
        state, closed = _shoot_step(case, state, omega, steps_per_period, scale, closed)

    def settled() -> np.ndarray:
        # with shooting only a closed orbit counts: just past a fold the flow lingers by the ghost of the lost
        # orbit, where the stroboscopic steps shrink for a while and the plain estimate would stop too early
        if shooting:
            return closed
        return resid <= settle_tol if settle_tol is not None else np.zeros(lanes, dtype=bool)

    while done.max() < cap and np.any(active := ~settled()):  # the lanes still active have done the most
        k = min(chunk, cap - int(done.max()))
        run = integrate_periods(case, state, k, steps_per_period, sample_every=steps_per_period, method=method,
                                rtol=rtol, atol=atol)
        state, done = np.where(active, run.y[-1], state), done + k * active
        size = np.where(np.isfinite(scale), scale, np.linalg.norm(scaled_strobe(run.y[-1:], omega)[0], axis=0))
        size = np.maximum(size, 1e-300)
        if run.y.shape[0] >= 3:
            resid = np.where(active, settle_residual(run.y, omega, size), resid)
        if shooting:
            closed |= ~np.all(np.isfinite(state), axis=0)  # escaped lanes stay NaN; nothing to settle
            state, closed = _shoot_step(case, state, omega, steps_per_period, size, closed)
    if shooting:
        resid = np.where(closed, SHOOT_TOL, resid)
    return state, done, resid


def _shoot_step(case: PendulumJoint, state: np.ndarray, omega: np.ndarray, steps_per_period: int, size: np.ndarray,
                closed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Replace each open lane's state by its Newton orbit where that is stable and within SHOOT_REACH of it."""
    orbit, conv, mult = shoot_orbit(case, state, omega, steps_per_period, SHOOT_TOL, size)
    reach = np.linalg.norm(scaled_strobe((orbit - state)[None], omega)[0], axis=0) / size
    take = ~closed & conv & (mult < 1.0) & (reach <= SHOOT_REACH)
    return np.where(take, orbit, state), closed | take


SHOOT_REACH = 0.25  # largest Newton correction accepted, relative to the amplitude (stable orbits only)
# Newton must close the orbit to this (relative): a true fixed point gets there quadratically, while just past a
# fold the map keeps a "ghost" where |Phi(P) - P| is small but not zero, which a loose tolerance would accept
SHOOT_TOL = 1e-8
