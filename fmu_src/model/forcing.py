"""Prescribed time functions: external or motor torque, and the base (input-plate) motion."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .elementwise import all_floats, as_number, cos, sin
from .errors import require
from .torque import ArrayLike


@dataclass(frozen=True)
class Harmonic:
    """T(t) = amplitude*cos(frequency*t + phase) + offset.

    ``frequency=0, phase=0`` with ``offset`` gives a constant torque; amplitude 0 gives none,
    which covers the three motor-torque cases of thesis Fig. 6.3 with one object.
    """

    amplitude: ArrayLike = 0.0  # N*m (or 1/s^2 in normalised studies)
    frequency: ArrayLike = 0.0  # rad/s
    phase: ArrayLike = 0.0  # rad
    offset: ArrayLike = 0.0  # N*m

    def __post_init__(self) -> None:
        require(np.isfinite(self.amplitude), "forcing.amplitude", "finite", self.amplitude)
        require(np.asarray(self.frequency) >= 0, "forcing.frequency", ">= 0 rad/s", self.frequency)

    def value(self, t: ArrayLike) -> np.ndarray:
        return self.amplitude * cos(self.frequency * as_number(t) + self.phase) + self.offset

    def value_on_floats(self):
        """``value`` at a float time with the parameters read once (elementwise.on_floats); the same operations."""
        amplitude, frequency, phase, offset = self.amplitude, self.frequency, self.phase, self.offset
        if not all_floats(amplitude, frequency, phase, offset):
            return self.value
        return lambda t: amplitude * cos(frequency * t + phase) + offset


@dataclass(frozen=True)
class BaseMotion:
    """Input-plate angle theta_b = amplitude*sin(frequency*t) (thesis Ch. 5.2.2)."""

    amplitude: ArrayLike = 0.0  # rad
    frequency: ArrayLike = 0.0  # rad/s

    def __post_init__(self) -> None:
        require(np.isfinite(self.amplitude), "base.amplitude", "finite", self.amplitude)
        require(np.asarray(self.frequency) >= 0, "base.frequency", ">= 0 rad/s", self.frequency)

    def angle(self, t: ArrayLike) -> np.ndarray:
        return self.amplitude * sin(self.frequency * as_number(t))

    def velocity(self, t: ArrayLike) -> np.ndarray:
        return self.amplitude * self.frequency * cos(self.frequency * as_number(t))

    def angle_on_floats(self):
        """``angle`` at a float time, parameters read once (elementwise.on_floats)."""
        amplitude, frequency = self.amplitude, self.frequency
        if not all_floats(amplitude, frequency):
            return self.angle
        return lambda t: amplitude * sin(frequency * t)

    def velocity_on_floats(self):
        """``velocity`` at a float time: amplitude * frequency * cos(frequency t), the product taken once
        (it is the first operation of ``velocity`` too)."""
        amplitude, frequency = self.amplitude, self.frequency
        if not all_floats(amplitude, frequency):
            return self.velocity
        speed = amplitude * frequency
        return lambda t: speed * cos(frequency * t)

    def acceleration(self, t: ArrayLike) -> np.ndarray:
        return -self.amplitude * self.frequency**2 * np.sin(self.frequency * np.asarray(t))
