"""The pendulum on the joint with a moving input plate: the physics inside both FMUs.

    I th'' + B (th' - thb') + tau(th - thb) + G(th) = T_ext + T cos(w_f t + phi)

with thb = u_angle + X sin(w_b t) and thb' = u_velocity + X w_b cos(w_b t). With the
inputs at zero and X = 0 it is the model core's ``PendulumJoint``; with T = 0 it is
``BaseExcitation``; with the plate driven by a motor model it is one half of
``SeriesElastic``. It is assembled from the model core's laws (torque, gravity,
``Harmonic``, ``BaseMotion``) so that the FMU and the native backend share the
physics; the C FMU mirrors this arithmetic operation for operation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from ..model import BaseMotion, CableGeometry, CableTorque, Gravity, Harmonic, PolynomialTorque
from ..model.errors import require
from ..model.torque import TorqueLaw
from .interface import GRAVITY_MODE_CODES, TORQUE_LAW_CODES


@dataclass(frozen=True)
class PlateInputs:
    """FMU inputs, held constant over a communication step (zero-order hold)."""

    torque: float = 0.0  # external torque on the output, N*m
    angle: float = 0.0  # input-plate angle, rad
    velocity: float = 0.0  # input-plate velocity, rad/s


@dataclass(frozen=True)
class JointOnPlate:
    inertia: float
    damping: float
    torque: TorqueLaw
    gravity: Gravity
    forcing: Harmonic
    base: BaseMotion
    internal_step: float

    @classmethod
    def from_values(cls, values: Mapping[str, float]) -> "JointOnPlate":
        """Build from FMU parameter values by name; raises ModelParameterError with the reason."""
        v = values
        require(v["inertia"] > 0, "inertia", "> 0 kg.m2", v["inertia"])
        require(v["damping"] >= 0, "damping", ">= 0 N.m.s/rad", v["damping"])
        require(v["internal_step"] > 0 and np.isfinite(v["internal_step"]), "internal_step", "> 0 s",
                v["internal_step"])
        for name in ("initial_angle", "initial_velocity", "forcing_phase"):
            require(np.isfinite(v[name]), name, "finite", v[name])
        modes = {code: mode for mode, code in GRAVITY_MODE_CODES.items()}
        require(v["gravity_mode"] in modes, "gravity_mode", f"one of {modes}", v["gravity_mode"])
        laws = {code: law for law, code in TORQUE_LAW_CODES.items()}
        require(v["torque_law"] in laws, "torque_law", f"one of {laws}", v["torque_law"])
        if laws[v["torque_law"]] == "cable":
            torque: TorqueLaw = CableTorque(v["cable_N"], v["cable_k"], v["cable_F0"],
                                            CableGeometry(v["cable_l3"], v["cable_lambda"], v["cable_lambda1"]))
        else:
            torque = PolynomialTorque(v["poly_a"], v["poly_y"])
        return cls(
            inertia=float(v["inertia"]), damping=float(v["damping"]), torque=torque,
            gravity=Gravity(modes[v["gravity_mode"]], v["mass"], v["length"], v["g"]),
            forcing=Harmonic(v["forcing_amplitude"], v["forcing_frequency"], v["forcing_phase"]),
            base=BaseMotion(v["base_amplitude"], v["base_frequency"]),
            internal_step=float(v["internal_step"]),
        )

    def plate(self, t: float, u: PlateInputs) -> tuple[float, float]:
        """Input-plate angle and velocity: the held inputs plus the internal base motion."""
        return u.angle + self.base.angle(t), u.velocity + self.base.velocity(t)

    def rhs(self, t: float, y: np.ndarray, u: PlateInputs) -> np.ndarray:
        th, om = y[0], y[1]
        thb, omb = self.plate(t, u)
        acc = (u.torque + self.forcing.value(t) - self.damping * (om - omb)
               - self.torque.torque(th - thb) - self.gravity.torque(th)) / self.inertia
        return np.array([om, acc], dtype=float)

    def advance(self, t0: float, y: np.ndarray, t1: float, u: PlateInputs) -> np.ndarray:
        """One communication step: the model core's fixed-step RK4 (``rk4_advance``: the same step count,
        step times and operation order) at ``internal_step``, on plain floats.

        Why not ``rk4_advance`` itself: on a 2-vector, numpy's per-call overhead is the whole cost (a dozen
        array operations per stage, numpy scalars in the laws); plain floats with ``math`` make the pythonfmu
        step ~15x faster (benchmarks/bench_fmu.py) with bitwise the same numbers where numpy's sin/cos/pow
        are libm's (tests/test_fmu_joint_scalar.py checks against ``rk4_advance`` of ``rhs``)."""
        span = t1 - t0
        if span <= 0:
            return np.array(y, dtype=float, copy=True)
        n = max(1, int(np.ceil(span / self.internal_step - 1e-12)))
        h = span / n
        acc = self.scalar_acceleration(u)
        th, om = float(y[0]), float(y[1])
        try:
            for i in range(n):
                t = t0 + i * h
                b1 = acc(t, th, om)
                a2, b2 = om + 0.5 * h * b1, acc(t + 0.5 * h, th + 0.5 * h * om, om + 0.5 * h * b1)
                a3, b3 = om + 0.5 * h * b2, acc(t + 0.5 * h, th + 0.5 * h * a2, om + 0.5 * h * b2)
                a4, b4 = om + h * b3, acc(t + h, th + h * a3, om + h * b3)
                th, om = (th + (h / 6.0) * (om + 2.0 * a2 + 2.0 * a3 + a4),
                          om + (h / 6.0) * (b1 + 2.0 * b2 + 2.0 * b3 + b4))
        except (OverflowError, ValueError):  # float ** overflowed, math.sin(inf): numpy would carry inf/NaN on
            return np.array([math.nan, math.nan])
        return np.array([th, om])

    def scalar_acceleration(self, u: PlateInputs) -> Callable[[float, float, float], float]:
        """th'' of ``rhs`` as a function of plain floats (t, th, om), same operation order; the laws the FMU
        offers in ``math`` (polynomial torque, exact/Taylor gravity, harmonic forcing, sine base motion),
        any other law through its own numpy code."""
        torque, gravity = _scalar_torque(self.torque), _scalar_gravity(self.gravity)
        ut, ua, uv = float(u.torque), float(u.angle), float(u.velocity)
        damping, inertia = float(self.damping), float(self.inertia)
        f, w, phase, offset = (float(x) for x in (self.forcing.amplitude, self.forcing.frequency,
                                                  self.forcing.phase, self.forcing.offset))
        x, wb = float(self.base.amplitude), float(self.base.frequency)
        xw = x * wb

        def acc(t: float, th: float, om: float) -> float:
            thb, omb = ua + x * math.sin(wb * t), uv + xw * math.cos(wb * t)
            return (ut + (f * math.cos(w * t + phase) + offset) - damping * (om - omb) - torque(th - thb)
                    - gravity(th)) / inertia

        return acc

    def outputs(self, t: float, y: np.ndarray, u: PlateInputs) -> dict[str, float]:
        """The FMU outputs at (t, y) with inputs u (alpha, joint torque and power feed through u)."""
        th, om = float(y[0]), float(y[1])
        thb, omb = self.plate(t, u)
        joint = float(self.torque.torque(th - thb) + self.damping * (om - omb))
        return {"theta": th, "omega": om, "alpha": float(self.rhs(t, y, u)[1]),
                "joint_torque": joint, "input_power": float(joint * omb)}


def _scalar_torque(law: TorqueLaw) -> Callable[[float], float]:
    """The joint torque law on a float: PolynomialTorque's expression, else the law's own (numpy) code."""
    if type(law) is PolynomialTorque:
        a, y = float(law.a), float(law.y)
        return lambda d: a * d + y * d**3
    return lambda d: float(law.torque(d))


def _scalar_gravity(gravity: Gravity) -> Callable[[float], float]:
    """Gravity.torque on a float, the same expressions."""
    mgl = float(gravity.mgl)
    if gravity.mode == "exact":
        return lambda th: mgl * math.sin(th)
    if gravity.mode == "taylor":
        return lambda th: mgl * (th - th**3 / 6.0)
    return lambda th: 0.0
