"""Quasi-static sweeps up and down through a forcing parameter, the state carried from step to step.

Both directions advance as one batch: at step i the up lane is at value[i] and the down lane at
value[n - 1 - i] (``paired_forcing``). ``frequency_sweep`` measures the steady state at each
frequency (adaptive settling, shooting, a secant predictor along the branch);
``amplitude_sweep`` keeps stroboscopic points at each forcing amplitude (bifurcation diagrams).
Both run on any ``period_lanes.PeriodEngine``: the native batched RK4 (the default) or a joint
FMU, whose lanes are initialised from the carried state at each new forcing value.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from fmu_src.model import PendulumJoint

from .measures import measure_trajectory
from .period_lanes import RK4, PeriodEngine
from .phase_integration import batch_shape, broadcast_state
from .poincare import scaled_strobe, stroboscopic_period


def paired_forcing(joint: PendulumJoint, field: str, values: np.ndarray, i: int,
                   shape: tuple[int, ...] = ()) -> tuple[PendulumJoint, np.ndarray]:
    """The joint at step i of an up/down sweep of ``forcing.<field>``: the up lane at values[i], the down
    lane at values[n - 1 - i] (axis 0 of the batch, before the joint's own batch ``shape``)."""
    n = values.size
    pair = np.array([values[i], values[n - 1 - i]]).reshape((2,) + (1,) * len(shape))
    return replace(joint, forcing=replace(joint.forcing, **{field: pair})), pair


@dataclass(frozen=True)
class SweepDirection:
    """Measures along one sweep direction, indexed like FrequencySweep.omega (ascending order)."""

    amplitude: np.ndarray  # (n_omega, *batch) half peak-to-peak
    first_harmonic: np.ndarray
    phase: np.ndarray
    final_state: np.ndarray  # state at the end of each frequency's measurement
    residual: np.ndarray  # estimated distance left to the orbit after settling (relative; inf: not contracting)
    strobe_mismatch: np.ndarray  # max |P[k+1] - P[k]| / amplitude over the measured periods (small: period 1)
    # settled before its period cap (residual <= settle_tol; with a fixed settle rule: a finite residual). A point
    # that hit the cap is mid-transient (e.g. by the ghost of a fold just passed): no branch point
    settled: np.ndarray


@dataclass(frozen=True)
class FrequencySweep:
    omega: np.ndarray
    up: SweepDirection
    down: SweepDirection
    # (n_omega, 2, *batch): periods each lane integrated before measuring, per step of the sweep; [:, 0] is
    # the up sweep at omega[i], [:, 1] the down sweep at omega[n - 1 - i] (both directions step together)
    settle_periods: np.ndarray


def frequency_sweep(joint: PendulumJoint, omegas: np.ndarray, settle_periods: int = 60, measure_periods: int = 10,
                    steps_per_period: int = 64, y0: np.ndarray | None = None,
                    initial_settle_periods: int | None = None, settle_tol: float | None = None,
                    check_every: int = 5, shoot: bool = False, predictor: bool = False,
                    engine: PeriodEngine = RK4) -> FrequencySweep:
    """Quasi-static sweep up and down through ``omegas``, the state carried from one frequency to the next.

    At each frequency: settle, then measure ``measure_periods``. Settling is either a fixed
    ``settle_periods`` or, with ``settle_tol``, adaptive: chunks of ``check_every`` periods
    until the extrapolated distance to the orbit (``settle_residual``, relative to the
    amplitude) is below ``settle_tol``, at most ``settle_periods``; each lane stops at its own
    criterion (see ``settle``), so a case's sweep does not depend on its batch. Light
    damping makes the fixed rule either slow or unconverged near resonance; the adaptive
    one spends the periods where the transient needs them; ``shoot`` (RK4, adaptive only, an
    engine with tangent dynamics: not an FMU) finishes transients by Newton shooting where
    that is safe (see ``settling.settle``). With
    ``predictor`` the carried stroboscopic state is first moved along the branch by the
    secant of the last two frequencies (where that step is below ``PREDICTOR_REACH`` of the
    amplitude, i.e. not across a jump): a frequency step then perturbs the orbit by O(dw^2)
    instead of O(dw), which is the slow continuous sweep's limit; without it a coarse step
    can knock the state off a branch whose basin narrows towards its fold, before the fold.
    ``initial_settle_periods``
    (default ``settle_periods``) bounds the first frequency, where the start from y0 (rest)
    has the longest transient. The up and down sweeps (and every case of a batched joint)
    form one lane set of shape (2, *batch) of ``engine`` per frequency, started from the
    carried state. Results are on ascending omega for both directions; a lane that escapes
    (non-finite state) stays NaN.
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
        with np.errstate(over="ignore", invalid="ignore"), engine.lanes(case, state, steps_per_period) as lanes:
            used[i], resid[i] = lanes.settle(pair, cap, settle_tol, check_every, scale, shoot)
            traj = lanes.advance(measure_periods)
            m = measure_trajectory(traj, steps_per_period, phase0)
            strobe = scaled_strobe(m.strobe, pair)
            size = np.where(m.amplitude > 0, m.amplitude, 1.0)
            mism[i] = np.max(np.linalg.norm(np.diff(strobe, axis=0), axis=1), axis=0) / size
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


PREDICTOR_REACH = 0.25  # largest secant step applied, relative to the amplitude


def predict_state(previous: np.ndarray, state: np.ndarray, omega: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """state + (state - previous) where that secant step is small against the amplitude (lanes finite)."""
    step = state - previous
    size = np.linalg.norm(scaled_strobe(step[None], omega)[0], axis=0) / scale
    return np.where(np.isfinite(size) & (size <= PREDICTOR_REACH), state + step, state)


def amplitude_sweep(joint: PendulumJoint, amplitudes: np.ndarray, y0: np.ndarray, steps_per_period: int,
                    initial_settle_periods: int, settle_periods: int, record_periods: int, max_period: int,
                    period_rtol: float, engine: PeriodEngine = RK4) -> tuple[np.ndarray, np.ndarray]:
    """Stroboscopic points (n_amp, record + 1, 2, 2 directions) on ascending amplitudes, and periods (n_amp, 2).

    At each amplitude: settle a fixed number of periods (``initial_settle_periods`` at the
    first), record ``record_periods``, classify the recorded points against the extent of the
    recorded trajectory (``stroboscopic_period``; 0: not periodic up to ``max_period``).
    """
    n = amplitudes.size
    spp = steps_per_period
    state = np.stack([y0, y0], axis=1)
    points = np.empty((n, record_periods + 1, 2, 2))
    extent = np.empty((n, 2))
    omega = np.asarray(joint.forcing.frequency, dtype=float)
    no_scale = np.full(state.shape[1:], np.nan)
    for i in range(n):
        case, _ = paired_forcing(joint, "amplitude", amplitudes, i)
        cap = initial_settle_periods if i == 0 else settle_periods
        with np.errstate(over="ignore", invalid="ignore"), engine.lanes(case, state, spp) as lanes:
            lanes.settle(omega, cap, None, cap, no_scale)
            rec = lanes.advance(record_periods)
        points[i] = rec.y[::spp]
        extent[i] = np.max(np.ptp(rec.y, axis=0), axis=0)  # attractor size: the tolerance's scale
        state = rec.y[-1]
    points[:, :, :, 1] = points[::-1, :, :, 1]
    extent[:, 1] = extent[::-1, 1]
    periods = np.zeros((n, 2), dtype=int)
    for i in range(n):
        for d in range(2):
            scale = float(extent[i, d]) if np.isfinite(extent[i, d]) else 0.0
            res = stroboscopic_period(points[i, :, :, d], scale, max_period, period_rtol)
            periods[i, d] = res.period or 0
    return points, periods
