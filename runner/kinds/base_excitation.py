"""Input plate driven by theta_b = X sin(w t), pendulum on the output plate (thesis Ch. 5.2.2).

model.md 3.2: I thp'' + B (thp' - thb') + tau(thp - thb) + G(thp) = 0. The thesis prints
the damping term with the wrong sign (its Eq. 5.1); the model core uses the dissipative
sign. Gravity is selectable (the thesis's Runge-Kutta run neglects it, its Adams run
keeps it). Columns: output angle theta, input angle theta_base, relative angle theta_rel.

Scalars: the largest |theta_rel| overall and in the first and the last input period
(the thesis says the output's own oscillation "later dies out"), and the largest
|theta| and |theta_base|.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from fmu_src.model import BaseExcitation as BaseExcitationSystem
from fmu_src.model import BaseMotion

from ..backends import get_backend
from ..study.quantities import Q
from ..study.schema import JointSpec, SimulationSpec, StateSpec, Strict, StudyBase
from . import TIME_DOMAIN, CaseResult, Kind, register_kind
from ._build import gravity, grid_and_options, initial_state, torque_law


class BaseMotionSpec(Strict):
    """theta_b = amplitude * sin(frequency * t)."""

    amplitude: Q("rad", "input-plate amplitude X")
    frequency: Q("rad/s", "input-plate angular frequency", gt=0)


class BaseExcitationStudy(StudyBase):
    kind: Literal["base_excitation"]
    model: JointSpec
    base: BaseMotionSpec
    initial: StateSpec = StateSpec()
    simulation: SimulationSpec


def system_of(case: BaseExcitationStudy) -> BaseExcitationSystem:
    m = case.model
    return BaseExcitationSystem(m.inertia, m.damping, torque_law(m.torque), gravity(m.gravity),
                                BaseMotion(case.base.amplitude, case.base.frequency))


def _max_abs_in(t: np.ndarray, x: np.ndarray, start: float, stop: float) -> float:
    mask = (t >= start) & (t <= stop)
    return float(np.max(np.abs(x[mask]))) if mask.any() else float("nan")


@register_kind
class BaseExcitationKind(Kind):
    name = "base_excitation"
    Study = BaseExcitationStudy
    backends = TIME_DOMAIN

    def run_case(self, case: BaseExcitationStudy, backend: str | None = None) -> CaseResult:
        name = backend or case.simulation.backend
        grid, options = grid_and_options(case.simulation)
        traj = get_backend(name).simulate(system_of(case), initial_state(case.initial), grid, options)
        t, rel = traj.time, traj["theta_rel"]
        period = 2.0 * np.pi / case.base.frequency
        scalars = {
            "theta_max_abs": float(np.max(np.abs(traj["theta"]))),
            "theta_base_max_abs": float(np.max(np.abs(traj["theta_base"]))),
            "theta_rel_max_abs": float(np.max(np.abs(rel))),
            "theta_rel_max_first_period": _max_abs_in(t, rel, t[0], t[0] + period),
            "theta_rel_max_last_period": _max_abs_in(t, rel, t[-1] - period, t[-1]),
            "theta_rel_final": float(rel[-1]),
        }
        units = {k: "rad" for k in scalars}
        return CaseResult(traj, scalars, units)
