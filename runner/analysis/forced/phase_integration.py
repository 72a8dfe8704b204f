"""Whole forcing periods of a forced PendulumJoint, integrated in the forcing phase tau = w t.

Integration runs in the forcing phase (dtau = w dt) so that every case of a batch has period
2 pi and one step size 2 pi / steps_per_period, even when the cases are driven at different
frequencies: the up and down branches of a sweep, and several sweeps, advance together. RK4 has
two implementations of one scheme in the model core (compiled kernels, vectorised numpy);
DOP853 (scipy, tight tolerances) is offered for references.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Callable, Literal

import numpy as np
from scipy.integrate import solve_ivp

from fmu_src.model import PendulumJoint, compiled, rk4_step

from ...backends.base import check_deadline

Method = Literal["rk4", "dop853"]
TWO_PI = 2.0 * np.pi


def batch_shape(joint: PendulumJoint) -> tuple[int, ...]:
    """Shape of the case batch implied by the joint's (possibly array-valued) parameters."""
    probe = (joint.forcing.value(0.0) + joint.torque.torque(0.0) + joint.gravity.torque(0.0) + joint.damping
             + np.asarray(joint.forcing.frequency)) / joint.inertia
    return tuple(np.shape(probe))


def forcing_frequency(joint: PendulumJoint) -> np.ndarray:
    freq = np.asarray(joint.forcing.frequency, dtype=float)
    if np.any(freq <= 0):
        raise ValueError("a periodic steady state needs a forcing frequency > 0")
    return freq


def phase_time_rhs(rhs: Callable[[np.ndarray, np.ndarray], np.ndarray], omega: np.ndarray) -> Callable:
    """d y / d tau = rhs(tau / w, y) / w: the same ODE in the forcing phase tau = w t."""
    return lambda tau, y: rhs(tau / omega, y) / omega


def rk4_phase_steps(rhs: Callable[[float, np.ndarray], np.ndarray], z: np.ndarray, n_steps: int, h: float,
                    first_step: int = 0) -> np.ndarray:
    """``n_steps`` RK4 steps of size h in tau, step i at tau = i h from i = first_step: the one loop that
    advances an augmented state (tangent vector, fundamental matrix) of the numpy rhs in forcing phase."""
    for i in range(first_step, first_step + n_steps):
        check_deadline(i * h, "forcing phase", "rad")  # the case's time limit (runner.backends.base.time_limit)
        z = rk4_step(rhs, i * h, z, h)
    return z


def use_kernels(joint: PendulumJoint, kernels: bool | None = None) -> bool:
    """Whether the tangent dynamics of ``joint`` (shooting, Floquet, Lyapunov) run on the compiled kernels.

    None (the default) takes them wherever they cover the joint, as ``integrate_periods`` does for
    the state: the analysis layer integrates such a joint with compiled kernels anyway, so numba
    is loaded and a tangent kernel adds only its own load (0.02-0.15 s from the disk cache, one
    (law, gravity) pair at a time), while the numpy variational RK4 costs ~0.25 ms a step; and
    the choice depends on the joint alone, never on the batch or on a call's size (a sweep's
    Newton iterations are small calls that add up), so a case takes one path in any batch.
    True insists (ValueError where not covered); False keeps numpy (references, benchmarks).
    """
    if kernels is None:
        return compiled.supports(joint)
    if kernels and not compiled.supports(joint):
        raise ValueError(f"no compiled tangent kernel for {type(joint).__name__} with "
                         f"{type(getattr(joint, 'torque', None)).__name__}")
    return bool(kernels)


@dataclass(frozen=True)
class PhaseTrajectory:
    """Samples y[k] (shape (n, n_state, *batch)) at forcing phases tau[k]; t = tau / omega."""

    tau: np.ndarray
    omega: np.ndarray
    y: np.ndarray

    @property
    def t(self) -> np.ndarray:
        extra = (None,) * np.ndim(self.omega)
        return self.tau[(slice(None),) + extra] / self.omega


def integrate_periods(joint: PendulumJoint, y0: np.ndarray, n_periods: int, steps_per_period: int = 128,
                      sample_every: int = 1, method: Method = "rk4", rtol: float = 1e-12,
                      atol: float = 1e-12, tau0: float = 0.0) -> PhaseTrajectory:
    """Integrate whole forcing periods from y0 at phase tau0 (a multiple of 2 pi keeps the phase).

    ``sample_every`` = steps_per_period records only stroboscopic points. RK4 takes
    steps of 2 pi / steps_per_period in tau (T / steps_per_period in t); DOP853 is
    evaluated on the same grid, integrating each case of the batch on its own.
    """
    omega = forcing_frequency(joint)
    check_deadline(float(np.max(tau0 / np.asarray(omega))))  # a batch runs whole; its time limit is checked between calls
    shape = batch_shape(joint)
    y = broadcast_state(y0, shape)
    if steps_per_period % sample_every:
        raise ValueError("sample_every must divide steps_per_period")
    n_steps = int(n_periods) * int(steps_per_period)
    h = TWO_PI / steps_per_period
    n_out = n_steps // sample_every + 1
    tau = tau0 + h * sample_every * np.arange(n_out)
    if method == "rk4":
        # one scheme, two implementations in the model core: compiled (numpy when numba is missing)
        # for the laws the kernels know, vectorised numpy for any other joint; equal to rounding
        if compiled.supports(joint):
            out = compiled.rk4_forced_periods(joint, y, int(n_periods), int(steps_per_period), sample_every, tau0)
        else:
            out = compiled.numpy_forced_periods(joint, y, n_steps, sample_every, h, tau0)
    elif method == "dop853":
        flat = y.reshape(2, -1)
        res = np.empty((n_out, 2, flat.shape[1]))
        w_all = np.broadcast_to(omega, shape).reshape(-1) if shape else np.array([float(omega)])
        for j in range(flat.shape[1]):
            case = select_case(joint, shape, j)
            w = w_all[j]
            sol = solve_ivp(lambda t, s: case.rhs(t, s), (tau0 / w, tau[-1] / w), flat[:, j], method="DOP853",
                            t_eval=tau / w, rtol=rtol, atol=atol)
            if not sol.success:
                raise RuntimeError(f"DOP853 failed: {sol.message}")
            res[:, :, j] = sol.y.T
        out = res.reshape((n_out,) + y.shape)
    else:
        raise ValueError(f"unknown method {method!r}; use 'rk4' or 'dop853'")
    return PhaseTrajectory(tau=tau, omega=omega, y=out)


def broadcast_state(y0: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """A state of shape (2,) given for one case is copied to every case of the batch."""
    y0 = np.asarray(y0, dtype=float)
    if y0.ndim == 1:
        y0 = y0.reshape((2,) + (1,) * len(shape))
    return np.array(np.broadcast_to(y0, (2,) + np.broadcast_shapes(y0.shape[1:], shape)))


def select_case(joint: PendulumJoint, shape: tuple[int, ...], index: int) -> PendulumJoint:
    """The scalar joint of case ``index`` (flat) of a batched joint."""
    if not shape:
        return joint
    idx = np.unravel_index(index, shape)

    def pick(v):
        a = np.asarray(v)
        return float(np.broadcast_to(a, shape)[idx]) if a.ndim else v

    def pick_fields(obj):
        return replace(obj, **{f.name: pick(getattr(obj, f.name)) for f in fields(obj)
                               if isinstance(getattr(obj, f.name), (int, float, np.ndarray, np.floating))})

    return replace(pick_fields(joint), torque=pick_fields(joint.torque), gravity=pick_fields(joint.gravity),
                   forcing=pick_fields(joint.forcing))
