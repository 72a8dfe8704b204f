"""Whole forcing periods of a batch of forced cases on a joint FMU: the FMU's counterpart of ``integrate_periods``.

The FMU is driven by its internal harmonic source (``forcing_amplitude``, ``forcing_frequency``,
``forcing_phase``), so nothing is held over a communication step; its ``internal_step`` is
chosen so that it takes exactly the native number of RK4 steps per forcing period (a forcing
period T split into ``steps_per_period`` equal steps, as ``integrate_periods`` does in the
phase tau = w t: RK4 commutes with that linear change of time, so both schemes are the same
up to rounding). A communication step spans ``sample_every`` RK4 steps, so a run sampled only
at the stroboscopic points costs one fmi2DoStep per forcing period.

One instance per worker process (``shared_instance``, reset when a batch starts). The cases
of a batch are lanes: each lane is initialised once (its parameters are fixed after
initialisation) and its whole FMU state is kept as a snapshot (fmi2GetFMUstate) between
calls, so a settle loop of short chunks, or the up and down lanes of a sweep, continue
exactly where they stopped without re-initialising. A new forcing frequency or amplitude
is a new lane set, initialised from the carried (theta, theta'). ``FmuEngine`` makes such lane
sets for the loops of ``period_lanes`` (sweeps, forced run, basin map), so the FMU runs the
native loops themselves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fmu_src.model import PendulumJoint

from ...backends.base import check_deadline
from ...backends.fmu import FmuCallError, FmuInstance, resolve_fmu, shared_instance, system_values
from ..lyapunov import LyapunovEstimate
from .period_map import fd_floquet_exponent
from .phase_integration import TWO_PI, PhaseTrajectory, batch_shape, broadcast_state, forcing_frequency, select_case
from .settling import settle_lanes

FMU_BACKENDS = {"fmu": "c", "fmu_py": "py"}
# the internal step a hair above T / steps_per_period: the FMU takes ceil(span / internal_step - 1e-12) steps,
# and the rounding of a long run's span (t + h) - t must not add one
STEP_MARGIN = 1e-9
LYAPUNOV_NOTE = ("an FMU gives no tangent dynamics (no directional derivatives in the FMI 2 co-simulation "
                 "interface): no running Lyapunov exponent, only the Floquet one of periodic cases")
FLOQUET_NOTE = "exponent from Floquet multipliers of the FMU's period map by central differences (no tangent dynamics)"
FD_FLOQUET = "floquet (finite differences)"  # the lyapunov_method of such an exponent
SHOOT_NOTE = "Newton shooting needs the tangent dynamics, which an FMU does not give: settled by integration only"
# a refined jump bisects in w with Newton shooting: on an FMU sweep that part runs on the native RK4 of the same
# joint, from the FMU's carried state; the grid jumps (jump_frequency_*_grid) are the FMU's own
JUMP_NOTE = ("jumps refined past the grid by native RK4 shooting from the FMU sweep's carried state (an FMU gives "
             "no tangent dynamics); jump_frequency_*_grid are the FMU's own")


def lyapunov_note(estimate) -> str:
    """What the lyapunov_* scalars of an FMU case are: a finite-difference Floquet exponent, or nothing."""
    return FLOQUET_NOTE if estimate is not None else LYAPUNOV_NOTE


def is_fmu(backend: str | None) -> bool:
    return backend in FMU_BACKENDS


def fmu_of(backend: str) -> str:
    """The FMU a backend name runs: "c" (CompliantJoint.fmu) or "py" (CompliantJointPy.fmu)."""
    if backend not in FMU_BACKENDS:
        raise ValueError(f"{backend!r} is not an FMU backend; use one of {sorted(FMU_BACKENDS)}")
    return FMU_BACKENDS[backend]


@dataclass
class _Lane:
    joint: PendulumJoint
    omega: float
    snapshot: object = None  # the lane's FMU state between calls (None: the instance holds it, or not started)
    time: float = 0.0  # the lane's FMU time: it goes on over every advance, as the forcing's phase does
    y: np.ndarray = field(default_factory=lambda: np.zeros(2))
    alive: bool = True


class FmuLanes:
    """The cases of a (batched) forced joint as lanes of one FMU instance, advanced whole periods at a time.

    A ``period_lanes.PeriodLanes``: ``advance`` has the output of ``integrate_periods``, a
    PhaseTrajectory with y of shape (n_out, 2, *batch). A lane whose state becomes non-finite or
    whose |theta| passes ``escape`` stops there and reads NaN from then on (as a native lane that
    escapes). Settling is by integration alone: an FMU gives no tangent dynamics to shoot with.
    """

    def __init__(self, joint: PendulumJoint, y0: np.ndarray, steps_per_period: int, fmu: str = "c",
                 escape: float = np.inf):
        self.shape = np.broadcast_shapes(batch_shape(joint), np.shape(y0)[1:])  # as integrate_periods broadcasts
        self.omega = forcing_frequency(joint)
        self.steps_per_period = int(steps_per_period)
        self.escape = escape
        state = broadcast_state(y0, self.shape).reshape(2, -1)
        n = state.shape[1]
        w_all = np.broadcast_to(self.omega, self.shape).reshape(-1) if self.shape else np.array([float(self.omega)])
        self.lanes = [_Lane(select_case(joint, self.shape, j), float(w_all[j])) for j in range(n)]
        self.instance: FmuInstance = shared_instance(resolve_fmu(fmu), "periods")
        self._current: int | None = None
        self._started = False
        for j in range(n):
            self._start(j, state[:, j])

    def _start(self, j: int, y0: np.ndarray) -> None:
        """(Re-)initialise lane j at (theta, theta') = y0 at its current time."""
        lane = self.lanes[j]
        self._park()
        if self._started:
            self.instance.reset()
        self._started = True
        if lane.snapshot is not None:  # the lane's old state is of no more use
            self.instance.free_state(lane.snapshot)
            lane.snapshot = None
        lane.y, lane.alive = np.array(y0, dtype=float), True
        if not np.all(np.isfinite(lane.y)) or abs(lane.y[0]) > self.escape:
            lane.alive, lane.y = False, np.full(2, np.nan)
            return
        h = TWO_PI / (lane.omega * self.steps_per_period)
        self.instance.initialize(system_values(lane.joint, lane.y, h * (1.0 + STEP_MARGIN)), lane.time)
        self._current = j

    def _park(self) -> None:
        """Save the lane the instance holds into its snapshot (only needed when there are other lanes)."""
        if self._current is not None and len(self.lanes) > 1:
            lane = self.lanes[self._current]
            lane.snapshot = self.instance.get_state(lane.snapshot)
        self._current = None if len(self.lanes) > 1 else self._current

    def _select(self, j: int) -> None:
        if self._current == j:
            return
        self._park()
        self.instance.set_state(self.lanes[j].snapshot)
        self._current = j

    @property
    def state(self) -> np.ndarray:
        """The current state of every lane, shape (2, *batch)."""
        return np.stack([lane.y for lane in self.lanes], axis=1).reshape((2,) + self.shape)

    def set_state(self, y: np.ndarray) -> None:
        """Re-initialise the lanes whose state ``y`` (2, *batch) changes, at their current time."""
        flat = broadcast_state(y, self.shape).reshape(2, -1)
        for j, lane in enumerate(self.lanes):
            if not np.array_equal(flat[:, j], lane.y, equal_nan=True):
                self._start(j, flat[:, j])

    def advance(self, n_periods: int, sample_every: int = 1, tau0: float = 0.0,
                active: np.ndarray | None = None) -> PhaseTrajectory:
        """``n_periods`` whole forcing periods of every lane (or of the ``active`` ones; the others stay
        put and repeat their state), sampled every ``sample_every`` RK4 steps, the samples' phase from tau0."""
        spp = self.steps_per_period
        if spp % sample_every:
            raise ValueError("sample_every must divide steps_per_period")
        per_period = spp // sample_every
        n_out = int(n_periods) * per_period + 1
        out = np.empty((n_out, 2, len(self.lanes)))
        act = np.ones(len(self.lanes), bool) if active is None else np.broadcast_to(active, self.shape).reshape(-1)
        for j, lane in enumerate(self.lanes):
            out[0, :, j] = lane.y
            if not (act[j] and lane.alive):
                out[1:, :, j] = lane.y  # an inactive lane stays put; an escaped one stays NaN
                continue
            self._select(j)
            span = TWO_PI / lane.omega / per_period  # one communication step
            t0 = lane.time
            step = self.instance.stepper(("theta", "omega"))
            rows, escape = [], self.escape  # the samples as Python lists, into `out` once: ~1 us a step less
            for k in range(1, n_out):
                try:
                    y = step(t0 + (k - 1) * span, span)
                except FmuCallError as exc:
                    if not any("non-finite" in m for m in exc.messages):
                        raise
                    y = [math.nan, math.nan]
                if not (math.isfinite(y[0]) and math.isfinite(y[1])) or abs(y[0]) > escape:
                    out[k:, :, j] = np.nan
                    lane.alive, lane.y, self._current = False, np.full(2, np.nan), None
                    break
                rows.append(y)
                if k % per_period == 0:
                    check_deadline(t0 + k * span)
            if rows:
                out[1:1 + len(rows), :, j] = rows
            if lane.alive:
                lane.y = out[-1, :, j].copy()
            lane.time = t0 + (n_out - 1) * span
        tau = tau0 + TWO_PI / per_period * np.arange(n_out)
        return PhaseTrajectory(tau=tau, omega=self.omega, y=out.reshape((n_out, 2) + self.shape))

    def settle(self, omega: np.ndarray, cap: int, settle_tol: float | None, check_every: int, scale: np.ndarray,
               shoot: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """``settling.settle`` by integration alone (``shoot`` needs the tangent dynamics: not here): fixed ``cap``
        periods, or chunks until settle_residual <= settle_tol, where a lane that meets it is not advanced
        further while the others go on. Returns (periods, residual) per lane."""
        return settle_lanes(lambda k, active: self.advance(k, self.steps_per_period, active=active), omega, cap,
                            settle_tol, check_every, scale, self.shape)

    def close(self) -> None:
        """Free the lanes' snapshots (the instance itself stays with the worker)."""
        for lane in self.lanes:
            if lane.snapshot is not None:
                self.instance.free_state(lane.snapshot)
                lane.snapshot = None
        self._current = None

    def __enter__(self) -> "FmuLanes":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


@dataclass(frozen=True)
class FmuEngine:
    """A ``period_lanes.PeriodEngine`` on a joint FMU: "c" (CompliantJoint.fmu), "py" or a path to an .fmu."""

    fmu: str = "c"
    tangent: bool = False  # FMI 2 co-simulation gives no directional derivatives

    def lanes(self, joint: PendulumJoint, y0: np.ndarray, steps_per_period: int,
              escape: float = np.inf) -> FmuLanes:
        return FmuLanes(joint, y0, steps_per_period, self.fmu, escape)

    def exponent(self, joint: PendulumJoint, y_end: np.ndarray, periods: list[int | None], scales: np.ndarray,
                 steps_per_period: int, lyapunov_periods: int | None,
                 floquet_for_periodic: bool) -> tuple[LyapunovEstimate | None, str]:
        """Floquet multipliers of the FMU's period map by central differences when every case is periodic;
        otherwise none (the running Benettin estimate needs the tangent dynamics)."""
        if not (lyapunov_periods and floquet_for_periodic and all(periods)):
            return None, "none"
        found = np.array(periods).reshape(scales.shape)
        return fd_floquet_exponent(self, joint, y_end, found, scales, steps_per_period), FD_FLOQUET


def fmu_integrate_periods(joint: PendulumJoint, y0: np.ndarray, n_periods: int, steps_per_period: int = 128,
                          sample_every: int = 1, fmu: str = "c", tau0: float = 0.0) -> PhaseTrajectory:
    """``integrate_periods`` (RK4) on the FMU: the same samples, the same shapes, equal to rounding (``tau0`` a
    multiple of 2 pi: the FMU starts at phase 0, the samples' phase counts from tau0)."""
    with FmuLanes(joint, y0, steps_per_period, fmu) as lanes:
        return lanes.advance(n_periods, sample_every, tau0)
