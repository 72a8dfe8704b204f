"""Pure physics of the compliant joint: torque laws, gravity, forcing, equations of motion.

No files, no FMI, no YAML: the native backend, the pythonfmu slave and the tests use
this package, and the C FMU reimplements it and is held to it by tests. SI units.
"""

from .batch import can_stack, stack
from .errors import ModelParameterError
from .forcing import BaseMotion, Harmonic
from .gravity import GRAVITY_MODES, Gravity
from .stepping import rk4_advance, rk4_grid, rk4_step
from .stiffness import gravity_curvature, gravity_stiffness, restoring, tangent_stiffness
from .systems import (
    BaseExcitation,
    ParallelElastic,
    PendulumJoint,
    SeaErrorEquation,
    SeriesElastic,
    System,
)
from .torque import CableGeometry, CableTorque, PolynomialFit, PolynomialTorque, TorqueLaw, fit_polynomial

__all__ = [
    "BaseExcitation", "BaseMotion", "CableGeometry", "CableTorque", "GRAVITY_MODES", "Gravity",
    "Harmonic", "ModelParameterError", "ParallelElastic", "PendulumJoint", "PolynomialFit",
    "PolynomialTorque", "SeaErrorEquation", "SeriesElastic", "System", "TorqueLaw",
    "can_stack", "fit_polynomial", "gravity_curvature", "gravity_stiffness", "restoring", "rk4_advance",
    "rk4_grid", "rk4_step", "stack", "tangent_stiffness",
]
