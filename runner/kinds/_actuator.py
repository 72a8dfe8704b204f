"""Study sections shared by the actuator kinds (sea_dynamics, actuator_power; thesis Ch. 6).

A motor drives the pendulum either through the joint (SEA, model.md 3.3) or in parallel
with it (PEA, model.md 3.4). Both need the same parameters, so one spec builds every
model-core system of Chapter 6.
"""

from __future__ import annotations

from fmu_src.model import Harmonic, ParallelElastic, SeaErrorEquation, SeriesElastic

from ..study.quantities import Q
from ..study.schema import GravitySpec, Strict, TorqueSpec
from ._build import gravity, torque_law


class ActuatorSpec(Strict):
    """Motor, pendulum and the joint between them (I_m, I_p, B, tau, gravity)."""

    motor_inertia: Q("kg*m^2", "motor rotor inertia I_m", gt=0)
    inertia: Q("kg*m^2", "pendulum inertia I_p", gt=0)
    damping: Q("N*m*s/rad", "joint viscous damping B", ge=0) = 0.0
    torque: TorqueSpec
    gravity: GravitySpec = GravitySpec()


def series_elastic(spec: ActuatorSpec, motor_torque: Harmonic = Harmonic()) -> SeriesElastic:
    return SeriesElastic(spec.motor_inertia, spec.inertia, spec.damping, torque_law(spec.torque),
                         gravity(spec.gravity), motor_torque)


def parallel_elastic(spec: ActuatorSpec, motor_torque: Harmonic = Harmonic()) -> ParallelElastic:
    return ParallelElastic(spec.motor_inertia, spec.inertia, spec.damping, torque_law(spec.torque),
                           gravity(spec.gravity), motor_torque)


def error_equation(spec: ActuatorSpec, motor_torque: Harmonic = Harmonic()) -> SeaErrorEquation:
    """Eq. 6.6; it has no gravity term, so a spec with gravity on is refused rather than ignored."""
    if spec.gravity.mode != "off":
        raise ValueError("the SEA error equation (Eq. 6.6) neglects gravity: set actuator.gravity.mode: off "
                         "or use form: two_inertia")
    return SeaErrorEquation(spec.motor_inertia, spec.inertia, spec.damping, torque_law(spec.torque), motor_torque)


