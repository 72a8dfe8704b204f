"""Turn validated study sections into model-core objects (one place, shared by all kinds)."""

from __future__ import annotations

import numpy as np

from fmu_src.model import (
    BaseMotion,
    CableGeometry,
    CableTorque,
    Gravity,
    Harmonic,
    PendulumJoint,
    PolynomialTorque,
    TorqueLaw,
)

from ..backends import SolverOptions, TimeGrid
from ..study.schema import (
    CableTorqueSpec,
    GravitySpec,
    HarmonicSpec,
    JointSpec,
    SimulationSpec,
    StateSpec,
)


def torque_law(spec) -> TorqueLaw:
    if isinstance(spec, CableTorqueSpec):
        return CableTorque(spec.N, spec.k, spec.F0, CableGeometry(spec.l3, spec.lam, spec.lam1))
    return PolynomialTorque(spec.a, spec.y)


def gravity(spec: GravitySpec) -> Gravity:
    return Gravity(spec.mode, spec.mass, spec.length, spec.g)


def harmonic(spec: HarmonicSpec | None) -> Harmonic:
    if spec is None:
        return Harmonic()
    return Harmonic(spec.amplitude, spec.frequency, spec.phase, spec.offset)


def pendulum(joint: JointSpec, forcing: HarmonicSpec | None = None) -> PendulumJoint:
    return PendulumJoint(joint.inertia, joint.damping, torque_law(joint.torque), gravity(joint.gravity), harmonic(forcing))


def initial_state(spec: StateSpec) -> np.ndarray:
    return np.array([spec.theta, spec.omega], dtype=float)


def grid_and_options(sim: SimulationSpec) -> tuple[TimeGrid, SolverOptions]:
    return (TimeGrid(sim.t_end, sim.dt, sim.t_start),
            SolverOptions(sim.method, sim.rtol, sim.atol, sim.step, sim.theta_bound))


__all__ = ["BaseMotion", "grid_and_options", "gravity", "harmonic", "initial_state", "pendulum", "torque_law"]
