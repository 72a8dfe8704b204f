"""Gravity torque of the pendulum: exact m*g*l*sin(theta), its cubic Taylor form, or off.

The Taylor form is what the thesis's harmonic balance uses; keeping it selectable lets
a study compare the two (model.md section 3).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from .elementwise import all_floats, as_number, sin, zeros_like
from .errors import require
from .torque import ArrayLike

GravityMode = Literal["exact", "taylor", "off"]
GRAVITY_MODES: tuple[str, ...] = ("exact", "taylor", "off")


@dataclass(frozen=True)
class Gravity:
    mode: GravityMode = "off"
    mass: ArrayLike = 0.0  # kg
    length: ArrayLike = 0.0  # m, pivot to centre of mass
    g: ArrayLike = 9.81  # m/s^2

    def __post_init__(self) -> None:
        require(self.mode in GRAVITY_MODES, "gravity.mode", f"one of {GRAVITY_MODES}", self.mode)
        require(np.asarray(self.mass) >= 0, "gravity.mass", ">= 0 kg", self.mass)
        require(np.asarray(self.length) >= 0, "gravity.length", ">= 0 m", self.length)
        require(np.asarray(self.g) >= 0, "gravity.g", ">= 0 m/s^2", self.g)

    @property
    def mgl(self) -> ArrayLike:
        return 0.0 if self.mode == "off" else self.mass * self.g * self.length

    def torque(self, theta: ArrayLike) -> np.ndarray:
        th = as_number(theta)
        if self.mode == "exact":
            return self.mgl * sin(th)
        if self.mode == "taylor":
            return self.mgl * (th - th**3 / 6.0)
        return zeros_like(th)

    def torque_on_floats(self):
        """``torque`` for a float angle with m g l computed once (elementwise.on_floats); the same operations."""
        mgl = self.mgl
        if not all_floats(mgl):
            return self.torque
        if self.mode == "exact":
            return lambda th: mgl * sin(th)
        if self.mode == "taylor":
            return lambda th: mgl * (th - th**3 / 6.0)
        return lambda th: 0.0  # zeros_like of a float

    def potential(self, theta: ArrayLike) -> np.ndarray:
        th = np.asarray(theta)
        if self.mode == "exact":
            return self.mgl * (1.0 - np.cos(th))
        if self.mode == "taylor":
            return self.mgl * (th**2 / 2.0 - th**4 / 24.0)
        return np.zeros_like(th, dtype=float)
