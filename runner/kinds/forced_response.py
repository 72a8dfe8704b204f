"""One harmonically forced case: time series, phase portrait, stroboscopic section, period and chaos.

I th'' + B th' + G(th) + tau(th) = T cos(w t + phase) from a given initial state. The
integration runs in the forcing phase (runner.analysis.forced: fixed-step RK4, a
whole number of steps per forcing period), through a stated transient, then a window in
which the stroboscopic (Poincare) points give the period (runner.analysis.classify) and
the steady amplitude and phase are measured, then a variational run for the largest
Lyapunov exponent (runner.analysis.lyapunov). The transient needed is also detected (the
first stroboscopic point from which the found period repeats) and reported beside the
stated one, so an insufficient transient shows in the manifest. "chaotic" needs a
positive exponent that converged; "not periodic" alone is not chaos.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import Field, model_validator

from fmu_src.model import PendulumJoint, can_stack, stack

from ..backends.base import Trajectory, trajectory_from_states
from ..study.schema import HarmonicSpec, JointSpec, StateSpec, Strict, StudyBase
from . import TIME_DOMAIN, BatchedKind, CaseResult, Scalars, check_backend, register_kind
from ._build import initial_state, pendulum

if TYPE_CHECKING:  # the integrators (numba, scipy.integrate) are imported where a case runs: validate and schema skip them
    from ..analysis.classify import ForcedRun
    from ..analysis.forced.period_lanes import PeriodEngine


class ForcedIntegrationSpec(Strict):
    """Fixed-step RK4 in forcing periods: transient, classification window, Lyapunov run."""

    steps_per_period: int = Field(128, ge=16, le=4096, description="RK4 steps per forcing period")
    transient_periods: int = Field(300, ge=0, description="forcing periods discarded before measuring (stated)")
    window_periods: int = Field(64, ge=3, description="periods measured and classified after the transient")
    max_period: int = Field(16, ge=1, description="largest period (in forcing periods) looked for")
    period_rtol: float = Field(1e-6, gt=0, lt=1,
                               description="stroboscopic repeat tolerance, relative to the attractor size")
    lyapunov_periods: int = Field(500, ge=0, description="periods of the variational run (0: no exponent)")
    samples_per_period: int = Field(64, ge=4,
                                    description="stored samples per forcing period (divides steps_per_period)")

    @model_validator(mode="after")
    def _consistent(self):
        if self.window_periods < 2 * self.max_period + 1:
            raise ValueError(f"window_periods must be >= 2*max_period + 1 = {2 * self.max_period + 1}")
        if self.steps_per_period % self.samples_per_period:
            raise ValueError("samples_per_period must divide steps_per_period")
        return self


class ForcedResponseStudy(StudyBase):
    """A forcing case released from ``initial``; its steady state measured and classified."""

    kind: Literal["forced_response"]
    model: JointSpec
    forcing: HarmonicSpec
    initial: StateSpec = StateSpec()
    integration: ForcedIntegrationSpec = ForcedIntegrationSpec()

    @model_validator(mode="after")
    def _periodic_forcing(self):
        if self.forcing.frequency <= 0:
            raise ValueError("forcing.frequency must be > 0 (for an unforced release use kind free_vibration)")
        return self


def lane_states(y: np.ndarray, lane: int) -> np.ndarray:
    """States (n, 2) of case ``lane`` (flat index) of a batched series (n, 2, *batch)."""
    return y.reshape(y.shape[:2] + (-1,))[:, :, lane]


def lane_omega(run: ForcedRun, lane: int) -> float:
    w = run.window
    return float(np.broadcast_to(w.omega, w.y.shape[2:]).reshape(-1)[lane]) if np.ndim(w.omega) else float(w.omega)


def forced_scalars(run: ForcedRun, lane: int, forcing_phase: float, spec: ForcedIntegrationSpec) -> Scalars:
    """Manifest scalars of case ``lane`` (flat index) of a ForcedRun, each with its unit."""
    from ..analysis.classify import response_label
    from ..analysis.forced.measures import measure_trajectory
    from ..analysis.forced.phase_integration import PhaseTrajectory

    w = run.window
    omega, y = lane_omega(run, lane), lane_states(w.y, lane)
    per = run.periods[lane]
    closes = per.period is not None and ((len(w.tau) - 1) // run.steps_per_period) % per.period == 0
    m = measure_trajectory(PhaseTrajectory(w.tau, omega, y), run.steps_per_period, forcing_phase, periodic=closes)
    lyap = run.lyapunov
    idx = (np.unravel_index(lane, np.shape(lyap.exponent)) if lyap is not None and np.ndim(lyap.exponent) else ())
    s = Scalars()
    s.put("amplitude", float(m.amplitude), "rad")
    s.put("first_harmonic", float(m.first_harmonic), "rad")
    s.put("phase", float(m.phase), "rad")
    s.put("mean", float(m.mean), "rad")
    s.put("period", per.period, "1")
    s.put("max_period", spec.max_period, "1")
    s.put("period_mismatch", per.mismatch, "1")
    s.put("response", response_label(per, lyap, idx))
    transient = s.put("transient_periods", spec.transient_periods, "1")
    settled_at = s.put("settled_at_period", run.settled_at[lane], "1")
    s.put("strobe_theta", float(y[-1, 0]), "rad")
    s.put("strobe_omega", float(y[-1, 1]), "rad/s")
    s.put("transient_sufficient", settled_at is not None and settled_at <= transient)
    if lyap is not None:
        s.put("lyapunov_exponent", float(np.asarray(lyap.exponent)[idx]), "1/s")
        s.put("lyapunov_spread", float(np.asarray(lyap.spread)[idx]), "1/s")
        s.put("lyapunov_converged", bool(np.asarray(lyap.converged)[idx]))
        s.put("chaotic", bool(np.asarray(lyap.is_chaotic)[idx]))
    else:
        s.put("lyapunov_exponent", float("nan"), "1/s")
        s.put("lyapunov_spread", float("nan"), "1/s")
        s.put("lyapunov_converged", False)
        s.put("chaotic", None)
    s.put("lyapunov_method", run.lyapunov_method)
    return s


def forced_series(joint: PendulumJoint, run: ForcedRun, lane: int, samples_per_period: int) -> Trajectory:
    """Time series of case ``lane``: transient and window at ``samples_per_period``, flags for strobe and steady."""
    from ..analysis.forced.phase_integration import TWO_PI

    every = run.steps_per_period // samples_per_period  # the transient is already sampled so (run_forced_cases)
    tr_tau, tr_y = run.transient.tau, lane_states(run.transient.y, lane)
    w_tau, w_y = run.window.tau[every::every], lane_states(run.window.y, lane)[every::every]
    tau = np.concatenate([tr_tau, w_tau])
    states = np.concatenate([tr_y, w_y]).T
    t = tau / lane_omega(run, lane)
    traj = trajectory_from_states(joint, t, states)
    phase_index = np.round(tau / (TWO_PI / samples_per_period)).astype(int)
    traj.columns["strobe"] = (phase_index % samples_per_period) == 0
    traj.columns["steady"] = np.concatenate([np.zeros(tr_tau.size, bool), np.ones(w_tau.size, bool)])
    traj.columns["steady"][tr_tau.size - 1] = True  # the window starts at the transient's last point
    return traj


def initial_states(cases: list) -> np.ndarray:
    """The cases' initial states as one batch (2, n), or (2,) for a single case."""
    states = [initial_state(c.initial) for c in cases]
    return np.stack(states, axis=1) if len(states) > 1 else states[0]


def run_forced_cases(cases: list, joints: list[PendulumJoint], spec: ForcedIntegrationSpec,
                     engine: PeriodEngine) -> ForcedRun:
    """One ForcedRun over several cases with the same integration settings (stacked when possible)."""
    from ..analysis.classify import run_forced

    joint = stack(joints) if len(joints) > 1 else joints[0]
    return run_forced(joint, initial_states(cases), spec.transient_periods, spec.window_periods,
                      spec.steps_per_period, spec.max_period, spec.period_rtol, spec.lyapunov_periods,
                      spec.steps_per_period // spec.samples_per_period, engine=engine)


@register_kind
class ForcedResponse(BatchedKind):
    name = "forced_response"
    Study = ForcedResponseStudy
    backends = TIME_DOMAIN  # its own batched RK4 in forcing phase, or the FMU's (no Lyapunov exponent there)

    def run_batch(self, cases: list[ForcedResponseStudy], backend: str | None = None) -> list[CaseResult | Exception]:
        """Cases with the same integration settings and stackable models advance as one batch."""
        from ..analysis.forced import fmu_periods
        from ..analysis.forced.period_lanes import engine_for

        check_backend(self, backend)
        joints = [pendulum(c.model, c.forcing) for c in cases]
        specs = {c.integration for c in cases}
        if len(cases) > 1 and (len(specs) != 1 or not can_stack(joints)):
            return self.run_each(cases, backend)
        spec = cases[0].integration
        run = run_forced_cases(cases, joints, spec, engine_for(backend))
        out: list[CaseResult | Exception] = []
        for lane, (case, joint) in enumerate(zip(cases, joints)):
            try:
                scalars = forced_scalars(run, lane, case.forcing.phase, spec)
                if fmu_periods.is_fmu(backend):
                    scalars.put("lyapunov_note", fmu_periods.lyapunov_note(run.lyapunov))
                traj = forced_series(joint, run, lane, spec.samples_per_period)
                out.append(CaseResult.of(traj, scalars))
            except Exception as exc:  # one lane's failure is its own
                out.append(exc)
        return out
