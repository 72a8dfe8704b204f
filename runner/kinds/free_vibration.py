"""Free vibration of the pendulum on the joint (thesis Figs. 3.2, 4.2; Ch. 5.2.1).

I th'' + B th' + G(th) + tau(th) = 0 from a given initial state. Derived scalars: the
largest |theta|, the final state, the energy drift (a check for undamped cases) and the
mean period between upward crossings of theta through the equilibrium the record oscillates
about (``static_equilibrium``: a stable root of tau(theta) + G(theta) = 0 of the model, 0 for
the symmetric laws), each crossing read from the cubic Hermite through (theta, omega).
With ``reference_solution: true`` each case is also integrated with DOP853 at tight
tolerances, and the largest |theta - theta_ref| is recorded: the measure behind "RK4 and
the adaptive solver match closely" (thesis Fig. 3.2).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field


from fmu_src.model import PendulumJoint, can_stack, restoring, tangent_stiffness

from ..analysis.sampled import hermite_crossings, refined_max_abs
from ..backends import SolverOptions, get_backend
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


def static_equilibrium(joint: PendulumJoint, theta: np.ndarray, known: list[float] | None = None) -> float:
    """The stable equilibrium the record oscillates about: a root of tau + G = 0 with positive slope.

    Roots are bracketed on the range the record spans (sign changes of the restoring torque
    on a fine grid, refined by brentq); of the stable ones, the one nearest the final angle
    (where a damped record ends) is taken. Measuring crossings about the final sample
    instead biases the period of a decaying record (the level drifts with the envelope).
    Without a stable root in range, the final angle is used.

    ``known``: roots of the same model found for earlier records (a sweep's cases often share
    the model). A bracket that holds one of them takes it instead of running brentq again: the
    same root to brentq's 1e-15 (a bracket holding several roots may yield any of them either
    way); new roots are appended.
    """
    from scipy.optimize import brentq

    lo, hi = float(np.min(theta)), float(np.max(theta))
    grid = np.linspace(lo, hi, 4001) if hi > lo else np.array([lo])
    f = restoring(joint, grid)
    roots = [float(g) for g in grid[f == 0.0]]
    for i in np.flatnonzero(np.sign(f[:-1]) * np.sign(f[1:]) < 0):
        a, b = grid[i], grid[i + 1]
        root = next((r for r in known if a <= r <= b), None) if known is not None else None
        if root is None:
            root = brentq(lambda th: float(restoring(joint, th)), a, b, xtol=1e-15, rtol=1e-15)
            if known is not None:
                known.append(root)
        roots.append(root)
    stable = [r for r in roots if float(tangent_stiffness(joint, np.array(r))) > 0]
    if not stable:
        return float(theta[-1])
    return min(stable, key=lambda r: abs(r - float(theta[-1])))


def mean_period(t: np.ndarray, x: np.ndarray, dx: np.ndarray, level: float) -> float:
    """Mean spacing of upward crossings of x through ``level`` (NaN when < 2 crossings).

    Crossings are read from the cubic Hermite through (x, dx) (runner.analysis.sampled):
    fourth-order in the output interval, so a linear damped record gives 2 pi / w_d to
    ~1e-9 relative at 100 samples per period (its crossings of 0 are exactly pi / w_d apart).
    """
    tc = hermite_crossings(t, x, dx, level)
    if tc.size < 2:
        return float("nan")
    return float((tc[-1] - tc[0]) / (tc.size - 1))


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
        from ..backends.native import simulate_batch

        sims = {c.simulation.model_dump(exclude={"time_limit"}) .__repr__() for c in cases}
        names = {backend or c.simulation.backend for c in cases}
        systems = [pendulum(c.model) for c in cases]
        if len(sims) != 1 or names != {"native"} or cases[0].simulation.method != "rk4" or not can_stack(systems):
            return super().run_batch(cases, backend)
        grid, options = grid_and_options(cases[0].simulation)
        trajs = simulate_batch(systems, [initial_state(c.initial) for c in cases], grid, options)
        roots: dict[str, list[float]] = {}  # per distinct model: the equilibria found so far
        return [t if isinstance(t, Exception) else
                self._result(c, t, system, roots.setdefault(c.model.model_dump_json(), []))
                for c, t, system in zip(cases, trajs, systems)]

    def _result(self, case: FreeVibrationStudy, traj, joint: PendulumJoint | None = None,
                known_roots: list[float] | None = None) -> CaseResult:
        """A case's scalars; ``joint`` is ``pendulum(case.model)`` when the caller built it already."""
        joint = joint if joint is not None else pendulum(case.model)
        theta, energy = traj["theta"], traj.columns.get("energy")
        s = Scalars()
        s.put("theta_max_abs", refined_max_abs(traj.time, theta, traj["omega"]), "rad")  # read between samples
        s.put("theta_final", float(theta[-1]), "rad")
        s.put("omega_final", float(traj["omega"][-1]), "rad/s")
        level = static_equilibrium(joint, theta, known_roots)
        s.put("theta_equilibrium", level, "rad")
        s.put("period_mean", mean_period(traj.time, theta, traj["omega"], level), "s")
        if case.reference_solution:
            grid, options = grid_and_options(case.simulation)
            ref = get_backend("native").simulate(joint, initial_state(case.initial), grid,
                                                 SolverOptions(**REFERENCE_OPTIONS, theta_bound=options.theta_bound))
            s.put("theta_diff_vs_reference_max", float(np.max(np.abs(theta - ref["theta"]))), "rad")
        if energy is not None and case.model.damping == 0:  # conserved only without damping
            e0 = energy[0]
            s.put("energy_drift_rel", float(np.max(np.abs(energy - e0)) / abs(e0)) if e0 else float("nan"), "1")
        return CaseResult.of(traj, s)
