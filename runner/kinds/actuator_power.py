"""Motor torque and power of the SEA and the PEA for a prescribed output motion (thesis Ch. 6.4).

The pendulum follows theta_p = A sin(W t) (thesis: 0.45 sin 1.8t). Each case computes,
with runner.analysis.power, both configurations for one actuator (any torque law):

- PEA (model.md 3.4): theta_m = theta_p, T_m from the equation of motion, P = T_m theta_p';
- SEA (model.md 3.3): the pendulum line gives the motor angle (a first-order ODE in
  e = theta_m - theta_p from theta_m(0) = ``theta_m0``, or, with B = 0, the inversion of
  tau, which fails with a clear error where tau is not invertible on the needed range),
  the motor line gives T_m, and P = T_m theta_m'.

Series (time, angles, torques, powers, SEA error; Fig. 6.8) cover the settle and the
analysis cycles; the statistics (peak |P|, RMS and mean power, positive and net work per
cycle, damping dissipation per cycle, SEA motor-position error) cover the ``cycles``
analysis periods after ``settle_cycles`` (the SEA's start-up transient; the PEA has none,
and its statistics over the same window are those of any whole cycle).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import Field

from ..backends import Trajectory
from ..study.quantities import Q
from ..study.schema import Strict, StudyBase
from . import NATIVE, CaseResult, Kind, register_kind
from ._actuator import ActuatorSpec, parallel_elastic, series_elastic

if TYPE_CHECKING:  # the integrators (numba, scipy.integrate) load where a case runs: validate and schema skip them
    from ..analysis.power import PowerResult


class MotionSpec(Strict):
    """Prescribed pendulum angle theta_p = amplitude * sin(frequency * t)."""

    amplitude: Q("rad", "amplitude A") = 0.45
    frequency: Q("rad/s", "angular frequency W", gt=0) = 1.8


class PowerAnalysisSpec(Strict):
    cycles: int = Field(2, ge=1, le=100, description="whole periods the statistics cover")
    settle_cycles: int = Field(1, ge=0, le=100, description="periods skipped first (SEA start-up transient)")
    samples_per_cycle: int = Field(4000, ge=200, le=200_000)
    theta_m0: Q("rad", "SEA motor angle at t = 0 (the thesis starts the motor at rest at 0)") = 0.0


class ActuatorPowerStudy(StudyBase):
    kind: Literal["actuator_power"]
    actuator: ActuatorSpec
    motion: MotionSpec = MotionSpec()
    analysis: PowerAnalysisSpec = PowerAnalysisSpec()


STATISTICS = {"peak_power": "W", "rms_power": "W", "mean_power": "W", "positive_work": "J", "net_work": "J",
              "dissipated": "J", "stored_change": "J"}


def _statistics(prefix: str, r: PowerResult) -> tuple[dict, dict]:
    scalars = {f"{prefix}_{name}": float(getattr(r, name)) for name in STATISTICS}
    units = {f"{prefix}_{name}": unit for name, unit in STATISTICS.items()}
    # net work = dissipated + change of stored energy, per cycle (runner.analysis.power);
    # relative to the dissipation, undefined (NaN) without damping
    gap = abs(r.net_work - r.dissipated - r.stored_change)
    scalars[f"{prefix}_energy_balance_abs"], units[f"{prefix}_energy_balance_abs"] = float(gap), "J"
    scalars[f"{prefix}_energy_balance_rel"] = float(gap / abs(r.dissipated)) if r.dissipated != 0 else float("nan")
    units[f"{prefix}_energy_balance_rel"] = "1"
    return scalars, units


@register_kind
class ActuatorPower(Kind):
    name = "actuator_power"
    Study = ActuatorPowerStudy
    backends = NATIVE

    def run_case(self, case: ActuatorPowerStudy, backend: str | None = None) -> CaseResult:
        from ..analysis.power import SineMotion, pea_power, sea_power

        motion, an = SineMotion(case.motion.amplitude, case.motion.frequency), case.analysis
        sea = sea_power(series_elastic(case.actuator), motion, an.theta_m0, an.settle_cycles, an.cycles,
                        an.samples_per_cycle)
        # PEA over the same grid (no transient: every cycle is alike)
        pea = pea_power(parallel_elastic(case.actuator), motion, an.settle_cycles + an.cycles, an.samples_per_cycle)
        cols = {"theta_p": sea.theta_p, "omega_p": pea.omega_m,
                "pea_motor_torque": pea.motor_torque, "pea_power": pea.power,
                "sea_theta_m": sea.theta_m, "sea_omega_m": sea.omega_m, "sea_error": sea.error,
                "sea_motor_torque": sea.motor_torque, "sea_power": sea.power}
        units = {"theta_p": "rad", "omega_p": "rad/s", "pea_motor_torque": "N*m", "pea_power": "W",
                 "sea_theta_m": "rad", "sea_omega_m": "rad/s", "sea_error": "rad", "sea_motor_torque": "N*m",
                 "sea_power": "W"}
        scalars, sunits = _statistics("pea", pea)
        more, more_units = _statistics("sea", sea)
        scalars.update(more)
        sunits.update(more_units)
        scalars.update({"sea_max_abs_error": sea.max_abs_error, "sea_window_start": sea.window_start,
                        "peak_power_ratio_pea_sea": pea.peak_power / sea.peak_power,
                        "pea_peak_torque": float(np.max(np.abs(pea.motor_torque))),
                        "sea_peak_torque": float(np.max(np.abs(sea.motor_torque[sea.t >= sea.window_start])))})
        sunits.update({"sea_max_abs_error": "rad", "sea_window_start": "s", "peak_power_ratio_pea_sea": "1",
                       "pea_peak_torque": "N*m", "sea_peak_torque": "N*m"})
        return CaseResult(Trajectory(sea.t, cols, units), scalars, sunits)
