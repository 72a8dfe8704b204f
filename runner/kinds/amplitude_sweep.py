"""Bifurcation diagram against the forcing amplitude: stroboscopic points swept up and down.

One case is one sweep at a fixed forcing frequency. The forcing amplitude steps through a
grid upward and downward, the state carried from step to step (the two directions advance
as one RK4 batch in forcing-phase time, runner.analysis.forced.sweep.amplitude_sweep). At each amplitude
the response settles for a stated number of periods, then ``record_periods`` stroboscopic
points are kept and classified against the extent of the recorded trajectory
(runner.analysis.forced.poincare.stroboscopic_period): a period-p
response shows p points, a non-periodic one a cloud. No Lyapunov run here (forced_response
gives the exponent of a single case).

The case file is a long table: one row per stroboscopic point, with the direction, the
forcing amplitude, the period found there (0: not periodic up to max_period) and the
point (theta, omega).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from fmu_src.model import Harmonic

from ..backends.base import Trajectory
from ..study.quantities import Q
from ..study.schema import JointSpec, StateSpec, Strict, StudyBase
from . import TIME_DOMAIN, CaseResult, Kind, Scalars, register_kind
from ._build import initial_state, pendulum


class AmplitudeGridSpec(Strict):
    """num equally spaced forcing amplitudes from start to stop."""

    start: Q("N*m", "smallest forcing amplitude", ge=0)
    stop: Q("N*m", "largest forcing amplitude", gt=0)
    num: int = Field(ge=2, le=2000)

    @model_validator(mode="after")
    def _order(self):
        if self.stop <= self.start:
            raise ValueError("stop must be above start")
        return self


class AmplitudeIntegrationSpec(Strict):
    steps_per_period: int = Field(128, ge=16, le=4096)
    initial_settle_periods: int = Field(300, ge=0, description="periods settled at the first amplitude")
    settle_periods: int = Field(60, ge=0, description="periods settled after each amplitude step")
    record_periods: int = Field(33, ge=3, description="stroboscopic points kept per amplitude")
    max_period: int = Field(16, ge=1)
    period_rtol: float = Field(1e-5, gt=0, lt=1)

    @model_validator(mode="after")
    def _enough(self):
        if self.record_periods < 2 * self.max_period + 1:
            raise ValueError(f"record_periods must be >= 2*max_period + 1 = {2 * self.max_period + 1}")
        return self


class AmplitudeSweepStudy(StudyBase):
    """Sweep the forcing amplitude at a fixed frequency."""

    kind: Literal["amplitude_sweep"]
    model: JointSpec
    frequency: Q("rad/s", "forcing frequency", gt=0)
    phase: Q("rad", "forcing phase") = 0.0
    amplitudes: AmplitudeGridSpec
    initial: StateSpec = StateSpec()
    integration: AmplitudeIntegrationSpec = AmplitudeIntegrationSpec()


@register_kind
class AmplitudeSweep(Kind):
    name = "amplitude_sweep"
    Study = AmplitudeSweepStudy
    backends = TIME_DOMAIN  # native RK4 or the FMU's

    def run_case(self, case: AmplitudeSweepStudy, backend: str | None = None) -> CaseResult:
        from ..analysis.forced.period_lanes import engine_for
        from ..analysis.forced.sweep import amplitude_sweep

        base = pendulum(case.model)
        joint = replace(base, forcing=Harmonic(0.0, case.frequency, case.phase))
        amps = np.linspace(case.amplitudes.start, case.amplitudes.stop, case.amplitudes.num)
        spec = case.integration
        points, periods = amplitude_sweep(joint, amps, initial_state(case.initial), spec.steps_per_period,
                                          spec.initial_settle_periods, spec.settle_periods, spec.record_periods,
                                          spec.max_period, spec.period_rtol, engine_for(backend))
        n, m = points.shape[:2]
        cols: dict[str, list] = {"direction": [], "forcing_amplitude": [], "period": [], "theta": [], "omega": []}
        for d, name in enumerate(("up", "down")):
            cols["direction"] += [name] * (n * m)
            cols["forcing_amplitude"].append(np.repeat(amps, m))
            cols["period"].append(np.repeat(periods[:, d], m))
            cols["theta"].append(points[:, :, 0, d].ravel())
            cols["omega"].append(points[:, :, 1, d].ravel())
        table = {"direction": np.array(cols["direction"])}
        table.update({k: np.concatenate(cols[k]) for k in ("forcing_amplitude", "period", "theta", "omega")})
        s = Scalars()
        for d, name in enumerate(("up", "down")):
            not_one = np.flatnonzero(periods[:, d] != 1)
            s.put(f"first_amplitude_not_period1_{name}", float(amps[not_one[0]]) if not_one.size else float("nan"),
                  "N*m")
            s.put(f"max_period_found_{name}", int(periods[:, d].max()))
            s.put(f"not_periodic_points_{name}", int(np.sum(periods[:, d] == 0)))
        units = {"forcing_amplitude": "N*m", "theta": "rad", "omega": "rad/s", "period": "1"}
        return CaseResult.of(Trajectory(None, table, units), s)
