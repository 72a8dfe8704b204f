"""The forced analyses on a joint FMU: forced run (transient, window, period), frequency and amplitude sweeps, basins.

Each mirrors its native counterpart (``classify.run_forced``, ``sweep.frequency_sweep``,
``sweep.amplitude_sweep``, ``basins.basin_map``) step for step, with the periods integrated
by the FMU (``fmu_periods.FmuLanes``) instead of the native RK4, and returns the same result
types, so a kind stores and measures them the same way. What an FMU cannot give is left out
and said so: no tangent dynamics, hence no Lyapunov exponent and no Newton shooting (settling
is by integration alone, to the same adaptive criterion).
"""

from __future__ import annotations

from dataclasses import fields, replace

import numpy as np

from fmu_src.model import PendulumJoint

from ..basins import DIVERGED, NOT_PERIODIC, Attractor, Basins
from ..classify import ForcedRun
from ..lyapunov import LyapunovEstimate
from .fmu_periods import FmuLanes
from .measures import measure_trajectory
from .phase_integration import TWO_PI, batch_shape, broadcast_state
from .poincare import scaled_strobe, settle_residual, stroboscopic_period
from .sweep import FrequencySweep, SweepDirection, paired_forcing, predict_state


FD_STEP = 1e-6  # central-difference step of the period map, relative to the attractor size


def fd_floquet_exponent(joint: PendulumJoint, y_end: np.ndarray, periods: np.ndarray, scales: np.ndarray,
                        steps_per_period: int, fmu: str = "c") -> LyapunovEstimate:
    """Largest Lyapunov exponent of periodic orbits from Floquet multipliers of the FMU's period map.

    An FMU has no tangent dynamics, but its p-period map P can be differentiated by central
    differences: M e_i = (P(y + d e_i) - P(y - d e_i)) / 2d with d = FD_STEP times the orbit's
    size (theta' scaled by w), error O(d^2) against the variational monodromy. Then
    ln max|mu| / (p T), as ``floquet_exponent``. ``y_end`` (2, *batch) on orbits of ``periods``.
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
    lanes_joint = joint if shape else replace(joint, forcing=replace(joint.forcing,
                                                                     amplitude=np.array([joint.forcing.amplitude])))
    ends = np.full_like(starts, np.nan)
    with np.errstate(over="ignore", invalid="ignore"), \
            FmuLanes(_tile_lanes(lanes_joint, 4), starts, steps_per_period, fmu) as lanes:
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


def fmu_run_forced(joint: PendulumJoint, y0: np.ndarray, transient_periods: int, window_periods: int,
                   steps_per_period: int, max_period: int, rtol: float, sample_every: int = 1,
                   fmu: str = "c", floquet: bool = True) -> ForcedRun:
    """``run_forced`` on the FMU: transient (sampled every ``sample_every``), window, periods; with ``floquet``
    and every case periodic, the exponent from finite-difference Floquet multipliers (``fd_floquet_exponent``),
    else none (the running Benettin estimate needs the tangent dynamics)."""
    if window_periods < 2 * max_period + 1:
        raise ValueError(f"window_periods must be >= 2 max_period + 1 = {2 * max_period + 1}")
    spp = steps_per_period
    with FmuLanes(joint, y0, spp, fmu) as lanes:
        transient = lanes.advance(transient_periods, sample_every)
        window = lanes.advance(window_periods, 1)
    flat = window.y.reshape(window.y.shape[:2] + (-1,))
    strobe = flat[::spp]
    history = np.concatenate([transient.y[:: spp // sample_every], window.y[spp::spp]])
    history = history.reshape(history.shape[:2] + (-1,))
    periods, settled = [], []
    for j in range(flat.shape[2]):
        scale = float(np.max(np.ptp(flat[:, :, j], axis=0))) if np.all(np.isfinite(flat[:, :, j])) else 0.0
        res = stroboscopic_period(strobe[:, :, j], scale, max_period, rtol)
        periods.append(res)
        settled.append(None if res.period is None else _first_repeat(history[:, :, j], res.period, rtol * res.scale))
    found = [r.period for r in periods]
    if floquet and all(found):
        scales = np.array([r.scale for r in periods]).reshape(batch_shape(joint))
        lyap = fd_floquet_exponent(joint, window.y[-1], np.array(found).reshape(scales.shape), scales, spp, fmu)
        return ForcedRun(transient, window, periods, settled, lyap, spp, "floquet (finite differences)")
    return ForcedRun(transient, window, periods, settled, None, spp, "none")


def _first_repeat(points: np.ndarray, period: int, tol: float) -> int:
    d = np.linalg.norm(points[period:] - points[:-period], axis=1)
    bad = np.nonzero(~(d <= tol))[0]
    return 0 if bad.size == 0 else int(bad[-1] + 1)


def _settle(lanes: FmuLanes, omega: np.ndarray, cap: int, settle_tol: float | None, check_every: int,
            scale: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``settling.settle`` without shooting: fixed ``cap`` periods, or chunks until settle_residual < settle_tol;
    a lane that meets its criterion stops (is not advanced) while the others go on. Returns (periods, residual)."""
    chunk = cap if settle_tol is None else max(3, int(check_every))
    shape = lanes.state.shape[1:]
    done, resid = np.zeros(shape, dtype=int), np.full(shape, np.inf)
    while done.max() < cap:
        active = resid > settle_tol if settle_tol is not None else np.ones(shape, bool)
        if not np.any(active):
            break
        k = min(chunk, cap - int(done.max()))
        run = lanes.advance(k, lanes.steps_per_period, active)
        done = done + k * active
        last = run.y[-1]
        size = np.where(np.isfinite(scale), scale, np.linalg.norm(scaled_strobe(run.y[-1:], omega)[0], axis=0))
        size = np.maximum(size, 1e-300)
        if run.y.shape[0] >= 3:
            resid = np.where(active, settle_residual(run.y, omega, size), resid)
        resid = np.where(np.all(np.isfinite(last), axis=0), resid, 0.0)  # escaped: nothing to settle
    return done, resid


def fmu_frequency_sweep(joint: PendulumJoint, omegas: np.ndarray, settle_periods: int = 60,
                        measure_periods: int = 10, steps_per_period: int = 64, y0: np.ndarray | None = None,
                        initial_settle_periods: int | None = None, settle_tol: float | None = None,
                        check_every: int = 5, predictor: bool = False, fmu: str = "c") -> FrequencySweep:
    """``sweep.frequency_sweep`` (RK4, no shooting) on the FMU: up and down, the state carried between frequencies.

    At each frequency both directions' lanes are initialised on the FMU from the carried
    stroboscopic state (the parameters of an FMU are fixed once it is initialised), settle
    and are measured; within a frequency each lane continues from its own FMU state snapshot.
    """
    omegas = np.sort(np.asarray(omegas, dtype=float))
    shape = batch_shape(joint)
    full = (2,) + shape
    state = broadcast_state(np.zeros(2) if y0 is None else y0, full)
    n = omegas.size
    amp = np.empty((n,) + full)
    amp1, ph, resid, mism = (np.empty_like(amp) for _ in range(4))
    finals = np.empty((n, 2) + full)
    used = np.zeros((n,) + full, dtype=int)
    ok = np.zeros((n,) + full, dtype=bool)
    scale = np.full(full, np.nan)
    phase0 = float(np.asarray(joint.forcing.phase).flat[0])
    previous = None
    for i in range(n):
        case, pair = paired_forcing(joint, "frequency", omegas, i, shape)
        cap = initial_settle_periods if (i == 0 and initial_settle_periods is not None) else settle_periods
        carried = state
        if predictor and previous is not None:
            state = predict_state(previous, state, pair, scale)
        with np.errstate(over="ignore", invalid="ignore"), FmuLanes(case, state, steps_per_period, fmu) as lanes:
            used[i], resid[i] = _settle(lanes, pair, cap, settle_tol, check_every, scale)
            traj = lanes.advance(measure_periods, 1)
            traj = replace(traj, tau=traj.tau - traj.tau[0])
            m = measure_trajectory(traj, steps_per_period, phase0)
            strobe = scaled_strobe(m.strobe, pair)
            size = np.where(m.amplitude > 0, m.amplitude, 1.0)
            mism[i] = np.max(np.linalg.norm(np.diff(strobe, axis=0), axis=1), axis=0) / size
        # settled before the cap, as the native sweep judges it (an unsettled point is no branch point)
        ok[i] = resid[i] <= settle_tol if settle_tol is not None else np.isfinite(resid[i])
        previous, state = carried, traj.y[-1]
        scale = np.where(np.isfinite(m.amplitude) & (m.amplitude > 0), m.amplitude, 1.0)
        amp[i], amp1[i], ph[i], finals[i] = m.amplitude, m.first_harmonic, m.phase, state
    down = slice(None, None, -1)
    return FrequencySweep(
        omega=omegas,
        up=SweepDirection(amp[:, 0], amp1[:, 0], ph[:, 0], finals[:, :, 0], resid[:, 0], mism[:, 0], ok[:, 0]),
        down=SweepDirection(amp[down, 1], amp1[down, 1], ph[down, 1], finals[down, :, 1], resid[down, 1],
                            mism[down, 1], ok[down, 1]),
        settle_periods=used,
    )


def fmu_amplitude_sweep(joint: PendulumJoint, amplitudes: np.ndarray, y0: np.ndarray, steps_per_period: int,
                        initial_settle_periods: int, settle_periods: int, record_periods: int, max_period: int,
                        period_rtol: float, fmu: str = "c") -> tuple[np.ndarray, np.ndarray]:
    """``sweep.amplitude_sweep`` on the FMU: points (n_amp, record + 1, 2, 2 directions) and periods (n_amp, 2)."""
    n, spp = amplitudes.size, steps_per_period
    state = np.stack([y0, y0], axis=1)
    points = np.empty((n, record_periods + 1, 2, 2))
    extent = np.empty((n, 2))
    for i in range(n):
        case, _ = paired_forcing(joint, "amplitude", amplitudes, i)
        cap = initial_settle_periods if i == 0 else settle_periods
        with np.errstate(over="ignore", invalid="ignore"), FmuLanes(case, state, spp, fmu) as lanes:
            if cap:
                lanes.advance(cap, spp)
            rec = lanes.advance(record_periods, 1)
        points[i] = rec.y[::spp]
        extent[i] = np.max(np.ptp(rec.y, axis=0), axis=0)
        state = rec.y[-1]
    points[:, :, :, 1] = points[::-1, :, :, 1]
    extent[:, 1] = extent[::-1, 1]
    periods = np.zeros((n, 2), dtype=int)
    for i in range(n):
        for d in range(2):
            scale = float(extent[i, d]) if np.isfinite(extent[i, d]) else 0.0
            periods[i, d] = stroboscopic_period(points[i, :, :, d], scale, max_period, period_rtol).period or 0
    return points, periods


def fmu_basin_map(joint: PendulumJoint, theta0: np.ndarray, omega0: np.ndarray, transient_periods: int = 300,
                  window_periods: int = 40, steps_per_period: int = 128, max_period: int = 8, rtol: float = 1e-5,
                  match_rtol: float = 1e-4, escape: float = 1e6, fmu: str = "c") -> Basins:
    """``basins.basin_map`` on the FMU: every initial condition of the grid is a lane of one instance."""
    theta0, omega0 = np.asarray(theta0, dtype=float), np.asarray(omega0, dtype=float)
    th, om = np.meshgrid(theta0, omega0)
    y0 = np.stack([th.ravel(), om.ravel()])
    batched = replace(joint, forcing=replace(joint.forcing, amplitude=np.full(y0.shape[1],
                                                                             float(joint.forcing.amplitude))))
    with np.errstate(over="ignore", invalid="ignore"), FmuLanes(batched, y0, steps_per_period, fmu,
                                                               escape=escape) as lanes:
        settle = lanes.advance(transient_periods, steps_per_period)
        window = lanes.advance(window_periods, 1)
    y_end = settle.y[-1]
    diverged = ~np.all(np.isfinite(y_end), axis=0) | (np.abs(y_end[0]) > escape)
    strobe = window.y[::steps_per_period]
    sizes = np.max(np.ptp(window.y, axis=0), axis=0)
    scale = float(np.max(sizes[~diverged])) if np.any(~diverged) else 1.0
    labels = np.full(y0.shape[1], NOT_PERIODIC, dtype=int)
    labels[diverged] = DIVERGED
    cycles: list[np.ndarray] = []
    counts: list[int] = []
    periods: list[int] = []
    for i in np.nonzero(~diverged)[0]:
        res = stroboscopic_period(strobe[:, :, i], scale, max_period, rtol)
        if res.period is None:
            continue
        last = strobe[-1, :, i]
        for a, cyc in enumerate(cycles):
            if np.min(np.linalg.norm(cyc - last, axis=1)) <= match_rtol * scale:
                labels[i] = a
                counts[a] += 1
                break
        else:
            cycles.append(strobe[-res.period:, :, i].copy())
            counts.append(1)
            periods.append(res.period)
            labels[i] = len(cycles) - 1
    attractors = [Attractor(points=c, period=p, count=n) for c, p, n in zip(cycles, periods, counts)]
    return Basins(theta0=theta0, omega0=omega0, labels=labels.reshape(th.shape), attractors=attractors)
