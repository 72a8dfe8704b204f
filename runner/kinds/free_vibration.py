"""Free vibration of the pendulum on the joint (thesis Figs. 3.2, 4.2; Ch. 5.2.1).

I th'' + B th' + G(th) + tau(th) = 0 from a given initial state. Derived scalars: the
largest |theta|, the final state, the energy drift (a check for undamped cases) and the
mean period between upward zero crossings of theta (or of theta minus its final value).
With ``reference_solution: true`` each case is also integrated with DOP853 at tight
tolerances, and the largest |theta - theta_ref| is recorded: the measure behind "RK4 and
the adaptive solver match closely" (thesis Fig. 3.2).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from fmu_src.model import can_stack

from ..backends import SolverOptions, get_backend
from ..backends.native import simulate_batch
from ..study.schema import JointSpec, SimulationSpec, StateSpec, StudyBase
from . import TIME_DOMAIN, CaseResult, Kind, Scalars, register_kind
from ._build import grid_and_options, initial_state, pendulum


class FreeVibrationStudy(StudyBase):
    """Release the pendulum from ``initial`` and integrate to ``simulation.t_end``."""

    kind: Literal["free_vibration"]
    model: JointSpec
    initial: StateSpec = StateSpec()
    simulation: SimulationSpec
    reference_solution: bool = Field(False, description="also solve with DOP853 (rtol 1e-12, atol 1e-14) and "
                                                        "record max |theta - theta_ref| [rad]")


REFERENCE_OPTIONS = dict(method="dop853", rtol=1e-12, atol=1e-14)


def mean_period(t: np.ndarray, x: np.ndarray) -> float:
    """Mean spacing of upward crossings of x through its final value (NaN when < 2 crossings)."""
    centred = x - x[-1]
    up = np.flatnonzero((centred[:-1] < 0) & (centred[1:] >= 0))
    if len(up) < 2:
        return float("nan")
    # linear interpolation of the crossing instants
    tc = t[up] - centred[up] * (t[up + 1] - t[up]) / (centred[up + 1] - centred[up])
    return float(np.mean(np.diff(tc)))


@register_kind
class FreeVibration(Kind):
    name = "free_vibration"
    Study = FreeVibrationStudy
    backends = TIME_DOMAIN

    batchable = True

    def run_case(self, case: FreeVibrationStudy, backend: str | None = None) -> CaseResult:
        system = pendulum(case.model)
        grid, options = grid_and_options(case.simulation)
        traj = get_backend(backend or case.simulation.backend).simulate(system, initial_state(case.initial), grid, options)
        return self._result(case, traj)

    def run_batch(self, cases: list[FreeVibrationStudy], backend: str | None = None) -> list[CaseResult | Exception]:
        """Fixed-step RK4 cases on one grid with the native backend advance together."""
        sims = {c.simulation.model_dump(exclude={"time_limit"}) .__repr__() for c in cases}
        names = {backend or c.simulation.backend for c in cases}
        systems = [pendulum(c.model) for c in cases]
        if len(sims) != 1 or names != {"native"} or cases[0].simulation.method != "rk4" or not can_stack(systems):
            return super().run_batch(cases, backend)
        grid, options = grid_and_options(cases[0].simulation)
        trajs = simulate_batch(systems, [initial_state(c.initial) for c in cases], grid, options)
        return [t if isinstance(t, Exception) else self._result(c, t) for c, t in zip(cases, trajs)]

    def _result(self, case: FreeVibrationStudy, traj) -> CaseResult:
        theta, energy = traj["theta"], traj.columns.get("energy")
        s = Scalars()
        s.put("theta_max_abs", float(np.max(np.abs(theta))), "rad")
        s.put("theta_final", float(theta[-1]), "rad")
        s.put("omega_final", float(traj["omega"][-1]), "rad/s")
        s.put("period_mean", mean_period(traj.time, theta), "s")
        if case.reference_solution:
            grid, options = grid_and_options(case.simulation)
            ref = get_backend("native").simulate(pendulum(case.model), initial_state(case.initial), grid,
                                                 SolverOptions(**REFERENCE_OPTIONS, theta_bound=options.theta_bound))
            s.put("theta_diff_vs_reference_max", float(np.max(np.abs(theta - ref["theta"]))), "rad")
        if energy is not None and case.model.damping == 0:  # conserved only without damping
            e0 = energy[0]
            s.put("energy_drift_rel", float(np.max(np.abs(energy - e0)) / abs(e0)) if e0 else float("nan"), "1")
        return CaseResult.of(traj, s)
