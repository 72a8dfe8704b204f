"""The one interface of both joint FMUs, and the files generated from it.

Every variable is listed once here (name, type, causality, variability, unit, start,
description; the value reference is its position). The pythonfmu slave registers its
variables from this list; the C FMU's modelDescription.xml and its value-reference
header ``cj_interface.h`` are generated from it; the pythonfmu FMU's model description
is replaced by the same generator at build time. So the two FMUs cannot drift apart.

Equation of the FMU (the pendulum on the joint, model.md section 3, Eqs. 1 and 2)::

    I th'' + B (th' - thb') + tau(th - thb) + G(th) = T_ext + T cos(w_f t + phi)
    thb  = input_angle    + X sin(w_b t)
    thb' = input_velocity + X w_b cos(w_b t)

Inputs are held constant over a communication step (zero-order hold).

Besides the columns of each row, the table carries what the model descriptions declare
about a variable: its bounds (``BOUNDS``: min/max, and whether the FMU refuses the bound
itself), the enumeration type of ``gravity_mode`` and ``torque_law`` and a display unit
where users think in degrees or millimetres. The model-description writers live in
``fmu_src.build.model_description`` (build time only; this module is vendored into the
pythonfmu FMU and imports nothing of the build).
"""

from __future__ import annotations

import hashlib
import json
import math
import uuid
from dataclasses import asdict, dataclass
from typing import Literal

VarType = Literal["Real", "Integer"]
Causality = Literal["parameter", "input", "output"]

#: FMI 2.0 unit names -> SI base-unit exponents (unitDefinitions).
UNITS: dict[str, dict[str, int]] = {
    "s": {"s": 1},
    "rad": {"rad": 1},
    "rad/s": {"rad": 1, "s": -1},
    "rad/s2": {"rad": 1, "s": -2},
    "kg": {"kg": 1},
    "m": {"m": 1},
    "m/s2": {"m": 1, "s": -2},
    "kg.m2": {"kg": 1, "m": 2},
    "N": {"kg": 1, "m": 1, "s": -2},
    "N/m": {"kg": 1, "s": -2},
    "N.m": {"kg": 1, "m": 2, "s": -2},
    "N.m/rad": {"kg": 1, "m": 2, "s": -2, "rad": -1},
    "N.m/rad3": {"kg": 1, "m": 2, "s": -2, "rad": -3},
    "N.m.s/rad": {"kg": 1, "m": 2, "s": -1, "rad": -1},
    "W": {"kg": 1, "m": 2, "s": -3},
}

#: Display units a user thinks in: unit -> (display unit, factor); display value = factor * value.
DISPLAY_UNITS: dict[str, tuple[str, float]] = {
    "rad": ("deg", 180.0 / math.pi),
    "m": ("mm", 1000.0),
    "kg.m2": ("kg.mm2", 1e6),
}

GRAVITY_MODE_CODES: dict[str, int] = {"off": 0, "exact": 1, "taylor": 2}
TORQUE_LAW_CODES: dict[str, int] = {"polynomial": 0, "cable": 1}

#: Enumeration types: name -> (description, items (name, code, description)).
ENUMERATIONS: dict[str, tuple[str, tuple[tuple[str, int, str], ...]]] = {
    "GravityMode": ("Gravity torque model G(theta)", (
        ("off", GRAVITY_MODE_CODES["off"], "No gravity torque"),
        ("exact", GRAVITY_MODE_CODES["exact"], "m g l sin(theta)"),
        ("taylor", GRAVITY_MODE_CODES["taylor"], "m g l (theta - theta^3/6)"))),
    "TorqueLaw": ("Joint torque law tau(delta)", (
        ("polynomial", TORQUE_LAW_CODES["polynomial"], "a delta + y delta^3"),
        ("cable", TORQUE_LAW_CODES["cable"], "Cable mechanism of Li and Bai (2019)"))),
}


@dataclass(frozen=True)
class Variable:
    """One FMI scalar variable; ``vr`` is its value reference (its index in VARIABLES)."""

    vr: int
    name: str
    type: VarType
    causality: Causality
    unit: str | None
    start: float | int | None
    description: str
    #: Bounds (None: unbounded); ``*_open``: the bound itself is refused (> rather than >=).
    minimum: float | int | None = None
    minimum_open: bool = False
    maximum: float | int | None = None
    maximum_open: bool = False
    #: Enumeration type (a key of ENUMERATIONS) of an Integer variable; None for plain Integer.
    enumeration: str | None = None
    display_unit: str | None = None

    @property
    def variability(self) -> str:
        return "fixed" if self.causality == "parameter" else "continuous" if self.type == "Real" else "discrete"

    def bound_text(self) -> str:
        """The accepted range in words, as the FMUs' error messages give it: "> 0", "in (0, 1)"."""
        lo, hi = self.minimum, self.maximum
        if self.enumeration is not None:
            return "one of " + ", ".join(f"{code} {item}" for item, code, _ in ENUMERATIONS[self.enumeration][1])
        if lo is not None and hi is not None:
            return f"in {'(' if self.minimum_open else '['}{lo:g}, {hi:g}{')' if self.maximum_open else ']'}"
        if lo is not None:
            return f"{'>' if self.minimum_open else '>='} {lo:g}"
        if hi is not None:
            return f"{'<' if self.maximum_open else '<='} {hi:g}"
        return "finite"


#: name -> (minimum, minimum refused, maximum, maximum refused) of the bounded parameters.
#: internal_step >= 1e-9 s: a smaller step would make one communication step run for hours.
BOUNDS: dict[str, tuple[float | None, bool, float | None, bool]] = {
    "inertia": (0.0, True, None, False), "damping": (0.0, False, None, False),
    "mass": (0.0, False, None, False), "length": (0.0, False, None, False), "g": (0.0, False, None, False),
    "cable_N": (1, False, None, False), "cable_k": (0.0, True, None, False), "cable_F0": (0.0, False, None, False),
    "cable_l3": (0.0, True, None, False), "cable_lambda": (0.0, True, 1.0, True),
    "cable_lambda1": (0.0, True, None, False), "forcing_frequency": (0.0, False, None, False),
    "base_frequency": (0.0, False, None, False), "internal_step": (1e-9, False, None, False),
}
_ENUMERATION_OF = {"gravity_mode": "GravityMode", "torque_law": "TorqueLaw"}


def _build(rows: list[tuple]) -> tuple[Variable, ...]:
    out = []
    for i, (name, type_, causality, unit, start, description) in enumerate(rows):
        lo, lo_open, hi, hi_open = BOUNDS.get(name, (None, False, None, False))
        enum = _ENUMERATION_OF.get(name)
        if enum is not None:
            codes = [code for _, code, _ in ENUMERATIONS[enum][1]]
            lo, hi = min(codes), max(codes)
        display = DISPLAY_UNITS[unit][0] if unit in DISPLAY_UNITS else None
        out.append(Variable(i, name, type_, causality, unit, start, description, lo, lo_open, hi, hi_open, enum,
                            display))
    return tuple(out)


# Defaults: the thesis pendulum (Table 3.1), B of Ch. 5.1, tau1 of Table 4.2, exact gravity,
# released from 0.1 rad, so that the FMU simulates a meaningful case standalone.
VARIABLES: tuple[Variable, ...] = _build([
    ("inertia", "Real", "parameter", "kg.m2", 748.199e-6, "Pendulum inertia about the joint axis I (> 0)"),
    ("damping", "Real", "parameter", "N.m.s/rad", 22e-3, "Joint viscous damping B on the relative velocity (>= 0)"),
    ("mass", "Real", "parameter", "kg", 0.05138, "Pendulum mass m for the gravity torque (>= 0)"),
    ("length", "Real", "parameter", "m", 0.0932, "Pivot to centre of mass l (>= 0)"),
    ("g", "Real", "parameter", "m/s2", 9.81, "Gravitational acceleration (>= 0)"),
    ("gravity_mode", "Integer", "parameter", None, 1,
     "Gravity torque G: 0 off, 1 exact m g l sin(theta), 2 Taylor m g l (theta - theta^3/6)"),
    ("torque_law", "Integer", "parameter", None, 0,
     "Joint torque law tau(delta): 0 polynomial a delta + y delta^3, 1 cable mechanism (Li and Bai 2019)"),
    ("poly_a", "Real", "parameter", "N.m/rad", 1.3734157, "Polynomial law: linear coefficient a"),
    ("poly_y", "Real", "parameter", "N.m/rad3", 1.9261543, "Polynomial law: cubic coefficient y"),
    ("cable_N", "Integer", "parameter", None, 1, "Cable law: number of output pulleys wrapped N (>= 1)"),
    ("cable_k", "Real", "parameter", "N/m", 2800.0, "Cable law: spring stiffness k (> 0)"),
    ("cable_F0", "Real", "parameter", "N", 20.0, "Cable law: spring pretension F0 (>= 0)"),
    ("cable_l3", "Real", "parameter", "m", 0.030, "Cable law: geometry length l3 (> 0)"),
    ("cable_lambda", "Real", "parameter", None, 0.45, "Cable law: l1 = lambda l3, lambda in (0, 1)"),
    ("cable_lambda1", "Real", "parameter", None, 0.267, "Cable law: pulley radius R = lambda1 l3 (> 0)"),
    ("forcing_amplitude", "Real", "parameter", "N.m", 0.0, "Internal harmonic torque on the output: amplitude T"),
    ("forcing_frequency", "Real", "parameter", "rad/s", 0.0, "Internal harmonic torque: frequency w_f (>= 0)"),
    ("forcing_phase", "Real", "parameter", "rad", 0.0, "Internal harmonic torque: phase phi, T cos(w_f t + phi)"),
    ("base_amplitude", "Real", "parameter", "rad", 0.0, "Internal input-plate motion X sin(w_b t): amplitude X"),
    ("base_frequency", "Real", "parameter", "rad/s", 0.0, "Internal input-plate motion: frequency w_b (>= 0)"),
    ("initial_angle", "Real", "parameter", "rad", 0.1, "Output angle theta at the start time"),
    ("initial_velocity", "Real", "parameter", "rad/s", 0.0, "Output velocity theta' at the start time"),
    ("internal_step", "Real", "parameter", "s", 1e-4,
     "Internal step control: largest fixed RK4 step; each communication step is split into equal steps no longer than this (> 0)"),
    ("external_torque", "Real", "input", "N.m", 0.0, "External torque on the output T_ext (held over a communication step)"),
    ("input_angle", "Real", "input", "rad", 0.0,
     "Input-plate (base or motor) angle, added to the internal base motion (held over a communication step)"),
    ("input_velocity", "Real", "input", "rad/s", 0.0,
     "Input-plate velocity, added to the internal base motion's (held over a communication step)"),
    ("theta", "Real", "output", "rad", None, "Output (pendulum) angle theta"),
    ("omega", "Real", "output", "rad/s", None, "Output angular velocity theta'"),
    ("alpha", "Real", "output", "rad/s2", None, "Output angular acceleration theta''"),
    ("joint_torque", "Real", "output", "N.m",
     None, "Torque the joint transmits to the input plate, tau(theta - theta_b) + B (theta' - theta_b')"),
    ("input_power", "Real", "output", "W", None, "Power at the input plate, joint_torque * theta_b'"),
])

BY_NAME: dict[str, Variable] = {v.name: v for v in VARIABLES}
PARAMETERS = tuple(v for v in VARIABLES if v.causality == "parameter")
INPUTS = tuple(v for v in VARIABLES if v.causality == "input")
OUTPUTS = tuple(v for v in VARIABLES if v.causality == "output")
#: Outputs that depend on the inputs at the same instant (direct feedthrough).
FEEDTHROUGH: dict[str, tuple[str, ...]] = {
    "theta": (), "omega": (),
    "alpha": ("external_torque", "input_angle", "input_velocity"),
    "joint_torque": ("input_angle", "input_velocity"),
    "input_power": ("input_angle", "input_velocity"),
}


def defaults() -> dict[str, float | int]:
    """Start values of parameters and inputs by name."""
    return {v.name: v.start for v in VARIABLES if v.start is not None}


def interface_hash() -> str:
    """SHA-256 of the interface table: changes whenever a variable changes."""
    blob = json.dumps([asdict(v) for v in VARIABLES], sort_keys=True).encode()
    return hashlib.sha256(blob).hexdigest()


#: The continuous states (ME) and the variables that are their derivatives: der(theta) = omega,
#: der(omega) = alpha; both are outputs already, so no extra variable is needed.
STATES: tuple[str, ...] = ("theta", "omega")
DERIVATIVE_OF: dict[str, str] = {"omega": "theta", "alpha": "omega"}
#: What each output and each derivative depends on among the inputs and the states (the
#: ModelStructure's dependencies; time, the independent variable, is never listed). theta and
#: omega are the states themselves and depend on no input (as in the Reference FMUs).
DEPENDENCIES: dict[str, tuple[str, ...]] = {
    "theta": (), "omega": (),
    "alpha": ("theta", "omega", "external_torque", "input_angle", "input_velocity"),
    "joint_torque": ("theta", "omega", "input_angle", "input_velocity"),
    "input_power": ("theta", "omega", "input_angle", "input_velocity"),
}


def guid(model_identifier: str, digest: str = "") -> str:
    """Deterministic GUID of a model description (reproducible builds).

    ``digest`` is a hash of the sources that make the FMU's physics (the C builds pass
    theirs), so the GUID / instantiationToken changes whenever the physics changes.
    """
    key = f"compliant-joint/{model_identifier}/{interface_hash()}" + (f"/{digest}" if digest else "")
    return "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, key)) + "}"


def model_description(model_identifier: str, **kwargs) -> bytes:
    """FMI 2.0 modelDescription.xml of this interface (``fmu_src.build.model_description.fmi2``).

    Imported lazily: this module travels inside the pythonfmu FMU, the build does not.
    """
    from fmu_src.build.model_description import fmi2

    return fmi2(model_identifier, **kwargs)
