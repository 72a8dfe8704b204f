"""Inverse dynamics and motor power of the SEA and PEA for a prescribed output motion (thesis Ch. 6.4).

The pendulum follows theta_p(t) = A sin(W t). The PEA has the motor on the output
(theta_m = theta_p); its torque follows directly from model.md section 3 item 4. The SEA
has the joint between motor and pendulum; its pendulum line, in e = theta_m - theta_p,

    I_p thp'' + G(thp) = tau(e) + B e'

(the form of the model core's ``SeriesElastic``; the thesis's tau(thp - thm) is -tau(e) for
the odd laws of the project) is a first-order ODE for e when B > 0, so only theta_m(0) is
free: the thesis's theta_m(0) = theta_m'(0) = 0 over-determines it. We take
theta_m(0) = 0 (``theta_m0``); theta_m'(0) then follows from the ODE. The transient decays
like exp(-k t / B), k the joint stiffness (milliseconds here); cycle statistics skip
``settle_cycles`` whole periods. With B = 0 the line is algebraic, tau(e) = I_p thp'' + G(thp),
and is inverted on the monotone branch of tau through 0, or refused with a clear error.

The motor torque comes from the motor line, T_m = I_m thm'' + B e' + tau(e), with e' and
thm'' = thp'' + e'' from the (differentiated) pendulum line at the same instant, never by
finite differences of samples; P = T_m thm'. The systems of the model core carry the
parameters; their ``motor_torque`` field is ignored here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.integrate import solve_ivp, trapezoid
from scipy.optimize import newton

from fmu_src.model import elementwise
from fmu_src.model import (ModelParameterError, ParallelElastic, PolynomialTorque, SeriesElastic, TorqueLaw,
                           gravity_curvature, gravity_stiffness)

# LSODA with the exact (scalar) Jacobian -k(e)/B for the SEA error ODE: it is stiff (k/B is
# 270-4900 1/s for the Table 6.1 joints against the 1.8 rad/s motion), and an explicit
# DOP853 at rtol 1e-12 takes 10-100 times longer for the same e(t) (agreement ~5e-13 rad).
RTOL, ATOL = 1e-11, 1e-15


@dataclass(frozen=True)
class SineMotion:
    """Prescribed output angle theta_p = amplitude * sin(frequency * t) (thesis: 0.45 sin 1.8t)."""

    amplitude: float = 0.45  # rad
    frequency: float = 1.8  # rad/s

    @property
    def period(self) -> float:
        return 2.0 * np.pi / self.frequency

    def derivatives(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
        """theta and its first four time derivatives at t, exactly."""
        A, w = self.amplitude, self.frequency
        wt = w * (t if isinstance(t, float) else np.asarray(t, dtype=float))
        s, c = elementwise.sin(wt), elementwise.cos(wt)
        return A * s, A * w * c, -A * w**2 * s, -A * w**3 * c, A * w**4 * s


@dataclass(frozen=True)
class PowerResult:
    """Time series and whole-cycle statistics of one actuator configuration (SI).

    Statistics cover ``cycles`` whole periods from ``window_start`` (after any transient);
    works are per cycle. Energy balance: ``net_work = dissipated + stored_change``, where
    stored_change is the change of kinetic + joint + gravity energy over the window per
    cycle (zero for a periodic motion).
    """

    configuration: str  # "SEA" or "PEA"
    t: np.ndarray  # s
    theta_p: np.ndarray  # rad
    theta_m: np.ndarray  # rad
    omega_m: np.ndarray  # rad/s
    alpha_m: np.ndarray  # rad/s^2
    motor_torque: np.ndarray  # N*m
    power: np.ndarray  # W, T_m * omega_m
    error: np.ndarray  # rad, theta_m - theta_p (zero for the PEA)
    window_start: float  # s
    cycles: int
    peak_power: float  # W, max |P| in the window
    rms_power: float  # W
    mean_power: float  # W
    positive_work: float  # J per cycle, integral of max(P, 0)
    net_work: float  # J per cycle, integral of P
    dissipated: float  # J per cycle, integral of B * (relative velocity)^2
    stored_change: float  # J per cycle
    max_abs_error: float  # rad, max |theta_m - theta_p| in the window


def _stiffness_slope(law: TorqueLaw, delta: np.ndarray) -> np.ndarray:
    """d^2 tau / d delta^2: exact for the polynomial, a central difference of the stiffness otherwise.

    Only the B = 0 SEA needs it. The cable law's stiffness already contains a central
    difference (model core), so h = 1e-4 balances truncation (~h^2) against its ~1e-10
    relative noise (~1e-10/h): about 1e-6 relative.
    """
    if isinstance(law, PolynomialTorque):
        return 6.0 * law.y * np.asarray(delta)
    h = 1e-4
    return (law.stiffness(delta + h) - law.stiffness(delta - h)) / (2.0 * h)


def invert_torque(law: TorqueLaw, target: np.ndarray, max_deflection: float = np.pi, grid: int = 4001) -> np.ndarray:
    """delta with tau(delta) = target on the monotone branch of tau through delta = 0.

    Raises ModelParameterError when tau does not reach the targets within
    |delta| <= max_deflection, or when its stiffness is not positive on the needed range
    (then tau(delta) = target has no unique continuous solution).
    """
    r = np.asarray(target, dtype=float)
    lo, hi = min(float(r.min()), 0.0), max(float(r.max()), 0.0)
    ends = []
    for goal, sign in ((lo, -1.0), (hi, 1.0)):
        d = 1e-6
        while sign * float(law.torque(sign * d)) < sign * goal:
            if d >= max_deflection:
                raise ModelParameterError(
                    f"torque law does not reach {goal:.6g} N*m within |delta| <= {max_deflection:.6g} rad: "
                    "tau(delta) = target has no solution there")
            d = min(2.0 * d, max_deflection)
        ends.append(sign * d)
    d = np.linspace(ends[0], ends[1], grid)
    k = np.asarray(law.stiffness(d), dtype=float)
    if np.any(k <= 0.0):
        bad = d[np.argmax(k <= 0.0)]
        raise ModelParameterError(
            f"torque law is not invertible on [{ends[0]:.4g}, {ends[1]:.4g}] rad needed for "
            f"torques [{lo:.4g}, {hi:.4g}] N*m: stiffness <= 0 at delta = {bad:.4g} rad")
    guess = np.interp(r, np.asarray(law.torque(d), dtype=float), d)
    return np.asarray(newton(lambda x: law.torque(x) - r, guess, fprime=law.stiffness, tol=1e-15, maxiter=50))


@dataclass(frozen=True)
class SeaMotorSolution:
    """The SEA motor trajectory for a prescribed pendulum motion, as functions of time."""

    system: SeriesElastic
    motion: SineMotion
    error: Callable[[np.ndarray], np.ndarray]  # e(t) = theta_m - theta_p

    def error_rates(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """e, e', e'' at t; e' and e'' from the pendulum line and its time derivative."""
        s = self.system
        th, om, acc, jerk, snap = self.motion.derivatives(t)
        g1, g2 = gravity_stiffness(s.gravity, th), gravity_curvature(s.gravity, th)
        e = self.error(t)
        k = s.torque.stiffness(e)
        drive_rate = s.inertia * jerk + g1 * om  # d/dt (I_p thp'' + G(thp))
        if s.damping > 0:
            de = (s.inertia * acc + s.gravity.torque(th) - s.torque.torque(e)) / s.damping
            dde = (drive_rate - k * de) / s.damping
        else:  # tau(e) = I_p thp'' + G(thp): k e' = r',  k e'' + tau''(e) e'^2 = r''
            de = drive_rate / k
            drive_acc = s.inertia * snap + g2 * om**2 + g1 * acc
            dde = (drive_acc - _stiffness_slope(s.torque, e) * de**2) / k
        return e, de, dde

    def motor_torque(self, t: np.ndarray) -> np.ndarray:
        """T_m at t (motor line)."""
        return self.motor_line(self.motion.derivatives(t)[2], *self.error_rates(t))

    def motor_line(self, acc_p: np.ndarray, e: np.ndarray, de: np.ndarray, dde: np.ndarray) -> np.ndarray:
        """T_m = I_m (thp'' + e'') + B e' + tau(e)."""
        s = self.system
        return s.motor_inertia * (acc_p + dde) + s.damping * de + s.torque.torque(e)


def solve_sea_motor(system: SeriesElastic, motion: SineMotion, t_end: float, theta_m0: float = 0.0,
                    rtol: float = RTOL, atol: float = ATOL) -> SeaMotorSolution:
    """Motor trajectory of the SEA over [0, t_end]: LSODA on the error ODE (B > 0) or inversion (B = 0)."""
    s = system
    if s.damping > 0:
        def rhs(t, e):  # on floats (fmu_src.model.elementwise): ~10x cheaper per call, the same numbers
            th, _, acc, *_ = motion.derivatives(float(t))
            return [(s.inertia * acc + s.gravity.torque(th) - s.torque.torque(float(e[0]))) / s.damping]

        def jac(t, e):
            return np.atleast_2d(-s.torque.stiffness(e) / s.damping)

        e0 = theta_m0 - float(motion.derivatives(0.0)[0])
        sol = solve_ivp(rhs, (0.0, t_end), [e0], method="LSODA", jac=jac, rtol=rtol, atol=atol, dense_output=True)
        if not sol.success:
            raise RuntimeError(f"SEA error ODE failed: {sol.message}")
        return SeaMotorSolution(system, motion, lambda t: sol.sol(t)[0])

    def error(t):
        th, _, acc, *_ = motion.derivatives(t)
        return invert_torque(s.torque, np.atleast_1d(s.inertia * acc + s.gravity.torque(th))).reshape(np.shape(t))

    return SeaMotorSolution(system, motion, error)


def _grid(motion: SineMotion, settle_cycles: int, cycles: int, samples_per_cycle: int) -> tuple[np.ndarray, int]:
    """Uniform grid over settle + analysis cycles and the index where the analysis starts."""
    total = settle_cycles + cycles
    return np.linspace(0.0, total * motion.period, total * samples_per_cycle + 1), settle_cycles * samples_per_cycle


def _window_mean(values: np.ndarray) -> float:
    """Time average over a uniformly sampled window by the trapezoid rule.

    Over whole periods of a smooth periodic signal the trapezoid rule converges
    spectrally; across a transient it is second order in the sample spacing.
    """
    return float(trapezoid(values) / (values.size - 1))


def _summarise(configuration: str, t: np.ndarray, start: int, cycles: int, period: float, theta_p, theta_m,
               omega_m, alpha_m, torque, dissipation, stored) -> PowerResult:
    power = torque * omega_m
    p, err = power[start:], theta_m - theta_p
    return PowerResult(
        configuration, t, theta_p, theta_m, omega_m, alpha_m, torque, power, err,
        window_start=float(t[start]), cycles=cycles,
        peak_power=float(np.max(np.abs(p))),
        rms_power=float(np.sqrt(_window_mean(p**2))),
        mean_power=_window_mean(p),
        positive_work=_window_mean(np.maximum(p, 0.0)) * period,
        net_work=_window_mean(p) * period,
        dissipated=_window_mean(dissipation[start:]) * period,
        stored_change=float(stored[-1] - stored[start]) / cycles,
        max_abs_error=float(np.max(np.abs(err[start:]))),
    )


def pea_power(system: ParallelElastic, motion: SineMotion = SineMotion(), cycles: int = 2,
              samples_per_cycle: int = 4000) -> PowerResult:
    """PEA: T_m = (I_p + I_m) thp'' + B thp' + tau(thp) + G(thp), P = T_m thp' (no transient)."""
    t, start = _grid(motion, 0, cycles, samples_per_cycle)
    th, om, acc, *_ = motion.derivatives(t)
    s, total = system, system.inertia + system.motor_inertia
    torque = total * acc + s.damping * om + s.torque.torque(th) + s.gravity.torque(th)
    stored = 0.5 * total * om**2 + s.torque.potential(th) + s.gravity.potential(th)
    return _summarise("PEA", t, start, cycles, motion.period, th, th, om, acc, torque, s.damping * om**2, stored)


def sea_power(system: SeriesElastic, motion: SineMotion = SineMotion(), theta_m0: float = 0.0,
              settle_cycles: int = 1, cycles: int = 2, samples_per_cycle: int = 4000,
              rtol: float = RTOL, atol: float = ATOL) -> PowerResult:
    """SEA inverse dynamics (module docstring); statistics over ``cycles`` after ``settle_cycles``."""
    t, start = _grid(motion, settle_cycles, cycles, samples_per_cycle)
    motor = solve_sea_motor(system, motion, float(t[-1]), theta_m0, rtol, atol)
    s = system
    th, om, acc, *_ = motion.derivatives(t)
    e, de, dde = motor.error_rates(t)
    torque = motor.motor_line(acc, e, de, dde)
    omega_m = om + de
    stored = (0.5 * s.motor_inertia * omega_m**2 + 0.5 * s.inertia * om**2 + s.torque.potential(e)
              + s.gravity.potential(th))
    return _summarise("SEA", t, start, cycles, motion.period, th, th + e, omega_m, acc + dde, torque,
                      s.damping * de**2, stored)
