"""Slopes of the restoring torque: gravity's G'(theta) and G''(theta), and the tangent stiffness.

The variational equation, Floquet multipliers, harmonic balance's stability and the actuator
power's motor inversion all need d(tau + G)/d theta; one definition here keeps them the same
function of the same gravity modes (exact m g l sin, its cubic Taylor form, off).
"""

from __future__ import annotations

import numpy as np

from .gravity import Gravity
from .systems import PendulumJoint
from .torque import ArrayLike


def gravity_stiffness(gravity: Gravity, theta: ArrayLike) -> np.ndarray:
    """G'(theta) = d G / d theta [N*m/rad] of the gravity torque (exact, Taylor or off)."""
    th = np.asarray(theta)
    if gravity.mode == "exact":
        return gravity.mgl * np.cos(th)
    if gravity.mode == "taylor":
        return gravity.mgl * (1.0 - 0.5 * th**2)
    return np.zeros_like(th, dtype=float)


def gravity_curvature(gravity: Gravity, theta: ArrayLike) -> np.ndarray:
    """G''(theta) [N*m/rad^2] of the gravity torque (exact, Taylor or off)."""
    th = np.asarray(theta, dtype=float)
    if gravity.mode == "exact":
        return -gravity.mgl * np.sin(th)
    if gravity.mode == "taylor":
        return -gravity.mgl * th
    return np.zeros_like(th)


def restoring(joint: PendulumJoint, theta: ArrayLike) -> np.ndarray:
    """f(theta) = (tau(theta) + G(theta)) / I [1/s^2 per rad of response]: the restoring acceleration."""
    return (joint.torque.torque(theta) + joint.gravity.torque(theta)) / joint.inertia


def tangent_stiffness(joint: PendulumJoint, theta: ArrayLike) -> np.ndarray:
    """f'(theta) = (tau'(theta) + G'(theta)) / I [1/s^2], the coefficient of the variational equation."""
    return (joint.torque.stiffness(theta) + gravity_stiffness(joint.gravity, theta)) / joint.inertia
