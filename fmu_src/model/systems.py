"""Equations of motion of the five configurations of model.md section 3, in SI.

Each configuration is a small frozen object: named parameters validated on creation,
``rhs(t, y)`` for the integrators, and ``outputs(t, y)`` for the derived columns that a
result file carries (joint torque, input power, relative angle, ...). States are
arrays of shape (n_state,) or (n_state, n_cases): parameters may be arrays of shape
(n_cases,) so that one object advances a whole sweep at once.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from .elementwise import all_floats, on_floats, state
from .errors import require
from .forcing import BaseMotion, Harmonic
from .gravity import Gravity
from .torque import ArrayLike, PolynomialTorque, TorqueLaw


def _positive(value: ArrayLike, name: str) -> None:
    require(np.asarray(value) > 0, name, "> 0", value)


def _nonnegative(value: ArrayLike, name: str) -> None:
    require(np.asarray(value) >= 0, name, ">= 0", value)


@dataclass(frozen=True)
class System:
    """Common shape of a configuration: state names and units, rhs, outputs, energy."""

    state_names: ClassVar[tuple[str, ...]] = ("theta", "omega")
    state_units: ClassVar[tuple[str, ...]] = ("rad", "rad/s")

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def outputs(self, t: np.ndarray, y: np.ndarray) -> dict[str, tuple[np.ndarray, str]]:
        """Derived columns {name: (values, unit)} evaluated along a trajectory."""
        return {}

    def float_rhs(self):
        """``rhs`` for one case on plain floats (t a float, y a list of floats), as a closure whose parameters
        are read once (elementwise.on_floats): what the adaptive solvers call. The same operations as
        ``rhs``, so the same numbers; this default is ``rhs`` itself."""
        return self.rhs

    def _deriv(self, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """rhs evaluated along a whole trajectory y[:, k] at times t[k]."""
        return self.rhs(t, y)


@dataclass(frozen=True)
class PendulumJoint(System):
    """I th'' + B th' + G(th) + tau(th) = T(t): input plate fixed (Eqs. 2.9/2.11)."""

    inertia: ArrayLike
    damping: ArrayLike = 0.0
    torque: TorqueLaw = field(default_factory=lambda: PolynomialTorque(0.0, 0.0))
    gravity: Gravity = field(default_factory=Gravity)
    forcing: Harmonic = field(default_factory=Harmonic)

    def __post_init__(self) -> None:
        _positive(self.inertia, "inertia")
        _nonnegative(self.damping, "damping")

    def rhs(self, t, y):
        th, om = y[0], y[1]
        acc = (self.forcing.value(t) - self.damping * om - self.gravity.torque(th) - self.torque.torque(th)) / self.inertia
        return state(om, acc)

    def float_rhs(self):
        force, grav, tau = on_floats(self.forcing, "value"), on_floats(self.gravity, "torque"), on_floats(self.torque, "torque")
        damping, inertia = self.damping, self.inertia
        if not all_floats(damping, inertia):
            return self.rhs

        def rhs(t, y):
            th, om = y[0], y[1]
            return state(om, (force(t) - damping * om - grav(th) - tau(th)) / inertia)

        return rhs

    def energy(self, y: np.ndarray) -> np.ndarray:
        """Kinetic plus stored energy; conserved when damping and forcing are zero."""
        th, om = y[0], y[1]
        return 0.5 * self.inertia * om**2 + self.torque.potential(th) + self.gravity.potential(th)

    def outputs(self, t, y):
        th, om = y[0], y[1]
        acc = self._deriv(t, y)[1]
        return {
            "alpha": (acc, "rad/s^2"),
            "joint_torque": (np.asarray(self.torque.torque(th), dtype=float), "N*m"),
            "applied_torque": (np.broadcast_to(self.forcing.value(t), th.shape).astype(float), "N*m"),
            "input_power": (self.forcing.value(t) * om, "W"),
            "energy": (self.energy(y), "J"),
        }


@dataclass(frozen=True)
class BaseExcitation(System):
    """I thp'' + B (thp' - thb') + tau(thp - thb) + G(thp) = 0, thb = X sin(w t) (Eq. 5.1, sign fixed)."""

    inertia: ArrayLike
    damping: ArrayLike = 0.0
    torque: TorqueLaw = field(default_factory=lambda: PolynomialTorque(0.0, 0.0))
    gravity: Gravity = field(default_factory=Gravity)
    base: BaseMotion = field(default_factory=BaseMotion)

    def __post_init__(self) -> None:
        _positive(self.inertia, "inertia")
        _nonnegative(self.damping, "damping")

    def rhs(self, t, y):
        th, om = y[0], y[1]
        rel, rel_v = th - self.base.angle(t), om - self.base.velocity(t)
        acc = -(self.damping * rel_v + self.torque.torque(rel) + self.gravity.torque(th)) / self.inertia
        return state(om, acc)

    def float_rhs(self):
        angle, velocity = on_floats(self.base, "angle"), on_floats(self.base, "velocity")
        tau, grav = on_floats(self.torque, "torque"), on_floats(self.gravity, "torque")
        damping, inertia = self.damping, self.inertia
        if not all_floats(damping, inertia):
            return self.rhs

        def rhs(t, y):
            th, om = y[0], y[1]
            rel, rel_v = th - angle(t), om - velocity(t)
            return state(om, -(damping * rel_v + tau(rel) + grav(th)) / inertia)

        return rhs

    def outputs(self, t, y):
        th, om = y[0], y[1]
        thb, omb = self.base.angle(t), self.base.velocity(t)
        joint = self.torque.torque(th - thb) + self.damping * (om - omb)
        return {
            "alpha": (self._deriv(t, y)[1], "rad/s^2"),
            "theta_base": (np.broadcast_to(thb, th.shape).astype(float), "rad"),
            "omega_base": (np.broadcast_to(omb, th.shape).astype(float), "rad/s"),
            "theta_rel": (th - thb, "rad"),
            "joint_torque": (joint, "N*m"),
            "input_power": (joint * omb, "W"),
        }


@dataclass(frozen=True)
class SeriesElastic(System):
    """Two-inertia SEA (Eq. 6.2): the joint sits between motor and pendulum.

    I_m thm'' + B (thm' - thp') + tau(thm - thp) = T_m(t)
    I_p thp'' + B (thp' - thm') + tau(thp - thm) + G(thp) = 0
    """

    state_names: ClassVar[tuple[str, ...]] = ("theta", "omega", "theta_motor", "omega_motor")
    state_units: ClassVar[tuple[str, ...]] = ("rad", "rad/s", "rad", "rad/s")

    motor_inertia: ArrayLike
    inertia: ArrayLike
    damping: ArrayLike = 0.0
    torque: TorqueLaw = field(default_factory=lambda: PolynomialTorque(0.0, 0.0))
    gravity: Gravity = field(default_factory=Gravity)
    motor_torque: Harmonic = field(default_factory=Harmonic)

    def __post_init__(self) -> None:
        _positive(self.motor_inertia, "motor_inertia")
        _positive(self.inertia, "inertia")
        _nonnegative(self.damping, "damping")

    def rhs(self, t, y):
        thp, omp, thm, omm = y[0], y[1], y[2], y[3]
        joint = self.torque.torque(thm - thp) + self.damping * (omm - omp)
        acc_m = (self.motor_torque.value(t) - joint) / self.motor_inertia
        acc_p = (joint - self.gravity.torque(thp)) / self.inertia
        return state(omp, acc_p, omm, acc_m)

    def float_rhs(self):
        tau, motor, grav = on_floats(self.torque, "torque"), on_floats(self.motor_torque, "value"), on_floats(self.gravity, "torque")
        damping, motor_inertia, inertia = self.damping, self.motor_inertia, self.inertia
        if not all_floats(damping, motor_inertia, inertia):
            return self.rhs

        def rhs(t, y):
            thp, omp, thm, omm = y[0], y[1], y[2], y[3]
            joint = tau(thm - thp) + damping * (omm - omp)
            return state(omp, (joint - grav(thp)) / inertia, omm, (motor(t) - joint) / motor_inertia)

        return rhs

    def outputs(self, t, y):
        thp, omp, thm, omm = y[0], y[1], y[2], y[3]
        tm = np.broadcast_to(self.motor_torque.value(t), thp.shape).astype(float)
        return {
            "error": (thm - thp, "rad"),
            "joint_torque": (self.torque.torque(thm - thp) + self.damping * (omm - omp), "N*m"),
            "motor_torque": (tm, "N*m"),
            "motor_power": (tm * omm, "W"),
        }


@dataclass(frozen=True)
class SeaErrorEquation(System):
    """SEA without gravity in the error e = thm - thp (Eq. 6.6):

    I_m I_p e'' + B (I_m + I_p) e' + (I_m + I_p) tau(e) = I_p T_m(t)
    """

    state_names: ClassVar[tuple[str, ...]] = ("error", "error_rate")
    state_units: ClassVar[tuple[str, ...]] = ("rad", "rad/s")

    motor_inertia: ArrayLike
    inertia: ArrayLike
    damping: ArrayLike = 0.0
    torque: TorqueLaw = field(default_factory=lambda: PolynomialTorque(0.0, 0.0))
    motor_torque: Harmonic = field(default_factory=Harmonic)

    def __post_init__(self) -> None:
        _positive(self.motor_inertia, "motor_inertia")
        _positive(self.inertia, "inertia")
        _nonnegative(self.damping, "damping")

    def rhs(self, t, y):
        e, ed = y[0], y[1]
        im, ip = self.motor_inertia, self.inertia
        acc = (ip * self.motor_torque.value(t) - self.damping * (im + ip) * ed - (im + ip) * self.torque.torque(e)) / (im * ip)
        return state(ed, acc)

    def float_rhs(self):
        motor, tau = on_floats(self.motor_torque, "value"), on_floats(self.torque, "torque")
        damping, im, ip = self.damping, self.motor_inertia, self.inertia
        if not all_floats(damping, im, ip):
            return self.rhs

        def rhs(t, y):
            e, ed = y[0], y[1]
            return state(ed, (ip * motor(t) - damping * (im + ip) * ed - (im + ip) * tau(e)) / (im * ip))

        return rhs


@dataclass(frozen=True)
class ParallelElastic(System):
    """PEA (Eq. 6.3): (I_p + I_m) th'' + B th' + tau(th) + G(th) = T_m(t)."""

    motor_inertia: ArrayLike
    inertia: ArrayLike
    damping: ArrayLike = 0.0
    torque: TorqueLaw = field(default_factory=lambda: PolynomialTorque(0.0, 0.0))
    gravity: Gravity = field(default_factory=Gravity)
    motor_torque: Harmonic = field(default_factory=Harmonic)

    def __post_init__(self) -> None:
        _nonnegative(self.motor_inertia, "motor_inertia")
        _positive(self.inertia, "inertia")
        _nonnegative(self.damping, "damping")

    def rhs(self, t, y):
        th, om = y[0], y[1]
        total = self.inertia + self.motor_inertia
        acc = (self.motor_torque.value(t) - self.damping * om - self.torque.torque(th) - self.gravity.torque(th)) / total
        return state(om, acc)

    def outputs(self, t, y):
        th, om = y[0], y[1]
        tm = np.broadcast_to(self.motor_torque.value(t), th.shape).astype(float)
        return {"motor_torque": (tm, "N*m"), "motor_power": (tm * om, "W")}
