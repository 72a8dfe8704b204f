"""Joint torque laws tau(delta), delta = output angle minus input angle [rad].

Two laws: the fitted polynomial of the thesis (Eq. 2.10) and the cable mechanism of
Li and Bai (2019) as reconstructed in docs/model.md section 2.2. Everything
is SI: torque in N*m, lengths in m, k in N/m. All functions are vectorised over
numpy arrays so that batched integrators can pass arrays of cases.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Protocol, Union

import math

import numpy as np

from .elementwise import all_floats, as_number
from .errors import require

ArrayLike = Union[float, np.ndarray]


class TorqueLaw(Protocol):
    """What every torque law offers: torque, stiffness and stored energy."""

    def torque(self, delta: ArrayLike) -> np.ndarray: ...

    def stiffness(self, delta: ArrayLike) -> np.ndarray: ...

    def potential(self, delta: ArrayLike) -> np.ndarray: ...


@dataclass(frozen=True)
class PolynomialTorque:
    """tau = a*delta + y*delta**3 (hardening y > 0, softening y < 0, linear y = 0)."""

    a: ArrayLike  # N*m/rad
    y: ArrayLike = 0.0  # N*m/rad^3

    def __post_init__(self) -> None:
        require(np.isfinite(self.a), "torque.a", "a finite number", self.a)
        require(np.isfinite(self.y), "torque.y", "a finite number", self.y)

    def torque(self, delta: ArrayLike) -> np.ndarray:
        d = as_number(delta)
        return self.a * d + self.y * d**3

    def torque_on_floats(self):
        """``torque`` for a float deflection with a, y read once (elementwise.on_floats); the same operations."""
        if not all_floats(self.a, self.y):
            return self.torque
        a, y = self.a, self.y
        return lambda d: a * d + y * d**3

    def stiffness(self, delta: ArrayLike) -> np.ndarray:
        d = np.asarray(delta)
        return self.a + 3.0 * self.y * d**2

    def potential(self, delta: ArrayLike) -> np.ndarray:
        d = np.asarray(delta)
        return 0.5 * self.a * d**2 + 0.25 * self.y * d**4


@dataclass(frozen=True)
class CableGeometry:
    """Pulley geometry of one cable branch (model.md 2.2): l1 = lam*l3, R = lam1*l3, a = 4R."""

    l3: ArrayLike = 0.030  # m
    lam: ArrayLike = 0.45
    lam1: ArrayLike = 0.267

    def __post_init__(self) -> None:
        require(np.asarray(self.l3) > 0, "torque.l3", "> 0 m", self.l3)
        require((np.asarray(self.lam) > 0) & (np.asarray(self.lam) < 1), "torque.lam", "in (0, 1)", self.lam)
        require(np.asarray(self.lam1) > 0, "torque.lam1", "> 0", self.lam1)

    @property
    def l1(self) -> ArrayLike:
        return self.lam * self.l3

    @property
    def pulley_offset(self) -> ArrayLike:
        """a = 4R, the spacing term of Eq. 2.3 (not the polynomial coefficient a)."""
        return 4.0 * self.lam1 * self.l3

    def length(self, theta: ArrayLike) -> np.ndarray:
        """Cable length l(theta) of Eq. 2.2; accepts complex theta for the complex step."""
        th = np.asarray(theta)
        l1, l3, a = self.l1, self.l3, self.pulley_offset
        s = np.sin(th)
        l2sq = l1**2 + l3**2 - 2.0 * l1 * l3 * np.cos(th)
        db = np.sqrt(l2sq - a * l1 * s)
        eg = np.sqrt(l2sq + a * l1 * s)
        l_minus = np.sqrt(4.0 * l2sq - 4.0 * a * l1 * s + a**2)
        l_plus = np.sqrt(4.0 * l2sq + 4.0 * a * l1 * s + a**2)
        beta = np.arccos((a - 2.0 * l1 * s) / l_minus) - np.arccos(a / l_minus) + np.pi / 2
        gamma = np.arccos((a + 2.0 * l1 * s) / l_plus) - np.arccos(a / l_plus) + np.pi / 2
        return a * (beta + gamma) / 2.0 + db + eg

    def jacobian(self, theta: ArrayLike) -> np.ndarray:
        """J1 = dl/dtheta by the complex step: exact to rounding, no step-size trade-off."""
        h = 1e-30
        th = np.asarray(theta, dtype=float)
        return np.imag(self.length(th + 1j * h)) / h

    def jacobian_derivative(self, theta: ArrayLike) -> np.ndarray:
        """dJ1/dtheta = l''(theta), by a central difference of the exact J1 (error ~1e-10 relative)."""
        h = 1e-5
        th = np.asarray(theta, dtype=float)
        return (self.jacobian(th + h) - self.jacobian(th - h)) / (2.0 * h)

    @cached_property
    def rest_length(self) -> float:
        """l(0), as the array path computes it (the compiled kernels' packed value too)."""
        return float(self.length(0.0))

    def length_change(self, theta: ArrayLike) -> np.ndarray:
        """delta l = l(theta) - l(0)."""
        th = np.asarray(theta, dtype=float)
        return self.length(th) - self.length(np.zeros_like(th))


def cable_length_and_slope(th: float, l3: float, lam: float, lam1: float) -> tuple[float, float]:
    """Cable length l(th) of CableGeometry.length (same expression order) and dl/dth by hand, on floats.

    The float path of CableTorque.torque and, compiled, the kernels' (fmu_src.model.compiled): the
    slope is exact to ~1e-15 like the complex step of the array path, ~10x cheaper on one number."""
    l1 = lam * l3
    a = 4.0 * lam1 * l3
    s = math.sin(th)
    c = math.cos(th)
    l2sq = l1**2 + l3**2 - 2.0 * l1 * l3 * c
    dl2sq = 2.0 * l1 * l3 * s
    db = math.sqrt(l2sq - a * l1 * s)
    eg = math.sqrt(l2sq + a * l1 * s)
    lm = math.sqrt(4.0 * l2sq - 4.0 * a * l1 * s + a**2)
    lp = math.sqrt(4.0 * l2sq + 4.0 * a * l1 * s + a**2)
    u1 = (a - 2.0 * l1 * s) / lm
    u2 = a / lm
    v1 = (a + 2.0 * l1 * s) / lp
    v2 = a / lp
    beta = math.acos(u1) - math.acos(u2) + math.pi / 2
    gamma = math.acos(v1) - math.acos(v2) + math.pi / 2
    length = a * (beta + gamma) / 2.0 + db + eg
    ddb = (dl2sq - a * l1 * c) / (2.0 * db)
    deg = (dl2sq + a * l1 * c) / (2.0 * eg)
    dlm = (4.0 * dl2sq - 4.0 * a * l1 * c) / (2.0 * lm)
    dlp = (4.0 * dl2sq + 4.0 * a * l1 * c) / (2.0 * lp)
    du1 = (-2.0 * l1 * c - u1 * dlm) / lm
    du2 = -u2 * dlm / lm
    dv1 = (2.0 * l1 * c - v1 * dlp) / lp
    dv2 = -v2 * dlp / lp
    dbeta = -du1 / math.sqrt(1.0 - u1 * u1) + du2 / math.sqrt(1.0 - u2 * u2)
    dgamma = -dv1 / math.sqrt(1.0 - v1 * v1) + dv2 / math.sqrt(1.0 - v2 * v2)
    return length, a * (dbeta + dgamma) / 2.0 + ddb + deg


@dataclass(frozen=True)
class CableTorque:
    """T = N^2 k dl J1 + N F0 J1 (Eq. 2.1) with the reconstructed cable geometry."""

    N: ArrayLike  # number of output pulleys wrapped, integer >= 1
    k: ArrayLike  # spring stiffness, N/m
    F0: ArrayLike  # pretension, N
    geometry: CableGeometry = CableGeometry()

    def __post_init__(self) -> None:
        n = np.asarray(self.N)
        require((n >= 1) & (np.round(n) == n), "torque.N", "an integer >= 1", self.N)
        require(np.asarray(self.k) > 0, "torque.k", "> 0 N/m", self.k)
        require(np.asarray(self.F0) >= 0, "torque.F0", ">= 0 N", self.F0)

    @cached_property
    def _scalar_law(self) -> bool:
        """No parameter is an array: a float deflection can take the float path."""
        g = self.geometry
        return not any(isinstance(v, np.ndarray) for v in (self.N, self.k, self.F0, g.l3, g.lam, g.lam1))

    def torque(self, delta: ArrayLike) -> np.ndarray:
        g = self.geometry
        # one finite number: the float path (analytic slope); math.sin raises on inf where the array path gives NaN
        if isinstance(delta, float) and math.isfinite(delta) and self._scalar_law:
            length, j1 = cable_length_and_slope(delta, g.l3, g.lam, g.lam1)
            return (self.N**2 * self.k * (length - g.rest_length) + self.N * self.F0) * j1
        j1 = g.jacobian(delta)
        return (self.N**2 * self.k * g.length_change(delta) + self.N * self.F0) * j1

    def stiffness(self, delta: ArrayLike) -> np.ndarray:
        g = self.geometry
        j1 = g.jacobian(delta)
        dl = g.length_change(delta)
        return self.N**2 * self.k * j1**2 + (self.N**2 * self.k * dl + self.N * self.F0) * g.jacobian_derivative(delta)

    def potential(self, delta: ArrayLike) -> np.ndarray:
        """Energy whose derivative is the torque: N^2 k dl^2 / 2 + N F0 dl."""
        dl = self.geometry.length_change(delta)
        return 0.5 * self.N**2 * self.k * dl**2 + self.N * self.F0 * dl


@dataclass(frozen=True)
class PolynomialFit:
    """Least-squares a, y of tau ~ a*delta + y*delta^3 with its quality."""

    a: float
    y: float
    r2: float
    rms_residual: float
    half_range: float

    @property
    def law(self) -> PolynomialTorque:
        return PolynomialTorque(self.a, self.y)


def fit_polynomial(law: TorqueLaw, half_range: float = 0.9, n: int = 2001) -> PolynomialFit:
    """Fit a*delta + y*delta^3 to ``law`` on a uniform grid over [-half_range, half_range].

    The thesis does not state its range; +-0.9 rad is the most plausible (model.md 2.2).
    R^2 is 1 - SS_res/SS_tot with SS_tot about the mean, as spreadsheet trend lines report it.
    """
    require(half_range > 0, "half_range", "> 0 rad", half_range)
    require(n >= 3, "n", ">= 3 points", n)
    d = np.linspace(-half_range, half_range, n)
    tau = np.asarray(law.torque(d), dtype=float)
    basis = np.column_stack([d, d**3])
    (a, y), *_ = np.linalg.lstsq(basis, tau, rcond=None)
    resid = tau - basis @ np.array([a, y])
    ss_tot = float(np.sum((tau - tau.mean()) ** 2))
    r2 = 1.0 - float(np.sum(resid**2)) / ss_tot if ss_tot > 0 else 1.0
    return PolynomialFit(float(a), float(y), r2, float(np.sqrt(np.mean(resid**2))), float(half_range))
