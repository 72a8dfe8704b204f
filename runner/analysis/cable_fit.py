"""Polynomial fits of the cable torque law (thesis Ch. 2, 3.4; model.md section 2).

The thesis replaces the cable law T = N^2 k dl J1 + N F0 J1 by tau = a*delta + y*delta^3
fitted over an unstated range. This module computes those fits, where the cubic
coefficient changes sign with pretension (hardening -> softening), and a side-by-side
table against the thesis's published a, y. Nothing here is tuned to the tables: the
reconstructed law is not confirmed to reproduce them, so the table reports the gap.

Because the least-squares fit is linear in the data and the cable torque is linear in
N^2 k and in N F0, every fit splits into two geometry-only parts (``FitBasis``):
a = N^2 k a_k + N F0 a_f and y = N^2 k y_k + N F0 y_f. That gives a closed form for the
sign-change pretension, F0* = -N k y_k / y_f, against which the tests check ``brentq``,
and it lets the thesis's own tables be reduced to the same four numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from fmu_src.model import CableGeometry, CableTorque, TorqueLaw, fit_polynomial

N_MM = 1e-3  # N*mm -> N*m (the thesis gives a in N*mm/rad, y in N*mm/rad^3)
N_PER_MM = 1e3  # N/mm -> N/m
DEFAULT_HALF_RANGE = 0.9  # rad; the thesis does not state its range (model.md 2.2)
DEFAULT_POINTS = 2001


@dataclass(frozen=True)
class TorqueCurve:
    """Torque and stiffness d tau / d delta of a law on a grid of deflections (SI)."""

    delta: np.ndarray  # rad
    torque: np.ndarray  # N*m
    stiffness: np.ndarray  # N*m/rad


@dataclass(frozen=True)
class CubicFit:
    """tau ~ a*delta + y*delta^3 over [-half_range, half_range], with its residual series."""

    a: float  # N*m/rad
    y: float  # N*m/rad^3
    r2: float
    rms_residual: float  # N*m
    half_range: float  # rad
    delta: np.ndarray  # rad, the fit grid
    residual: np.ndarray  # N*m, law minus fit on the grid

    @property
    def behaviour(self) -> str:
        return "hardening" if self.y > 0 else "softening" if self.y < 0 else "linear"


@dataclass(frozen=True)
class FitBasis:
    """Geometry-only fit coefficients: a = N^2 k a_k + N F0 a_f, y = N^2 k y_k + N F0 y_f.

    a_k [m^2/rad], y_k [m^2/rad^3] per unit N^2 k [N/m]; a_f [m/rad], y_f [m/rad^3] per unit N F0 [N].
    """

    a_k: float
    y_k: float
    a_f: float
    y_f: float
    half_range: float

    def sign_change_pretension(self, N: float, k: float) -> float:
        """Closed-form F0 [N] at which y = 0 (inf where y_f = 0); k in N/m."""
        return -N * k * self.y_k / self.y_f if self.y_f != 0 else float("inf")


def torque_curve(law: TorqueLaw, half_range: float = DEFAULT_HALF_RANGE, n: int = DEFAULT_POINTS) -> TorqueCurve:
    """Torque and stiffness of ``law`` on a uniform grid over [-half_range, half_range]."""
    d = np.linspace(-half_range, half_range, n)
    return TorqueCurve(d, np.asarray(law.torque(d), dtype=float), np.asarray(law.stiffness(d), dtype=float))


def fit_cubic(law: TorqueLaw, half_range: float = DEFAULT_HALF_RANGE, n: int = DEFAULT_POINTS) -> CubicFit:
    """The model core's least-squares fit of a*delta + y*delta^3, plus the residual series."""
    fit = fit_polynomial(law, half_range, n)
    d = np.linspace(-half_range, half_range, n)  # the grid fit_polynomial uses
    residual = np.asarray(law.torque(d), dtype=float) - np.asarray(fit.law.torque(d), dtype=float)
    return CubicFit(fit.a, fit.y, fit.r2, fit.rms_residual, fit.half_range, d, residual)


def fit_basis(geometry: CableGeometry = CableGeometry(), half_range: float = DEFAULT_HALF_RANGE,
              n: int = DEFAULT_POINTS) -> FitBasis:
    """Split the cable fit into its N^2 k and N F0 parts (see the module docstring).

    The fit is linear in the data, so the F0 part is the fit at (N, k, F0) = (1, 1 N/m, 1 N)
    minus the fit at (1, 1 N/m, 0); the k part is the latter.
    """
    spring = fit_polynomial(CableTorque(1, 1.0, 0.0, geometry), half_range, n)
    both = fit_polynomial(CableTorque(1, 1.0, 1.0, geometry), half_range, n)
    return FitBasis(spring.a, spring.y, both.a - spring.a, both.y - spring.y, half_range)


def sign_change_pretension(N: float, k: float, half_range: float = DEFAULT_HALF_RANGE,
                           geometry: CableGeometry = CableGeometry(), f0_max: float = 1e4,
                           n: int = DEFAULT_POINTS) -> float:
    """F0 [N] at which the fitted cubic coefficient y changes sign (hardening below, softening above).

    k in N/m. Found by ``brentq`` on y(F0) over [0, f0_max]; raises ValueError when y has
    the same sign at both ends (no hardening/softening transition in that bracket).
    """
    def cubic(f0: float) -> float:
        return fit_polynomial(CableTorque(N, k, f0, geometry), half_range, n).y

    lo, hi = cubic(0.0), cubic(f0_max)
    if np.sign(lo) == np.sign(hi):
        raise ValueError(f"fitted y does not change sign for F0 in [0, {f0_max}] N "
                         f"(y(0) = {lo:.4g}, y({f0_max}) = {hi:.4g} N*m/rad^3)")
    return float(brentq(cubic, 0.0, f0_max, xtol=1e-10, rtol=1e-13))


@dataclass(frozen=True)
class ThesisCase:
    """One row of the thesis's fitted tables (model.md 2.1), stored in SI."""

    name: str
    source: str
    N: int
    k: float  # N/m
    F0: float  # N
    a: float  # N*m/rad
    y: float  # N*m/rad^3
    y_by_hand: bool = False  # the thesis set y = 0 instead of fitting it
    note: str = ""


def _case(name: str, source: str, N: int, k_n_per_mm: float, F0: float, a_nmm: float, y_nmm: float,
          **extra) -> ThesisCase:
    return ThesisCase(name, source, N, k_n_per_mm * N_PER_MM, F0, a_nmm * N_MM, y_nmm * N_MM, **extra)


THESIS_CASES: tuple[ThesisCase, ...] = (
    _case("tau1", "Table 4.2", 1, 2.8, 20, 1373.4157, 1926.1543),
    _case("tau2", "Table 4.2", 1, 2.8, 74, 4283.0136, 0.0, y_by_hand=True, note="y set to 0 by hand"),
    _case("tau3", "Table 4.2", 1, 2.8, 150, 8378.0031, -510.1081),
    _case("tau1_N3", "Table 6.1 / Fig. 2.5", 3, 2.8, 20, 5894.9685, 19584.2465,
          note="a as in Fig. 2.5; Table 6.1 prints 5895.9685"),
    _case("tau2_N3", "Table 6.1", 3, 2.8, 150, 26908.7307, 12275.4591),
    _case("tau3_N3", "Table 6.1", 3, 2.8, 450, 75402.0280, -4590.9733),
    _case("tau4_N3", "Table 6.1", 3, 2.8, 650, 107730.8928, -15835.2616),
    _case("base_test", "Table 5.2", 3, 6.942, 0, 6600.0619, 51342.7229),
)


@dataclass(frozen=True)
class TableRow:
    """Fit of the reconstructed cable law for one thesis case beside the thesis's a, y (SI)."""

    case: ThesisCase
    fit: CubicFit

    @property
    def a_rel_diff(self) -> float:
        """(a_fit - a_thesis) / |a_thesis|."""
        return _rel_diff(self.fit.a, self.case.a)

    @property
    def y_rel_diff(self) -> float:
        """(y_fit - y_thesis) / |y_thesis|; NaN where the thesis's y is 0."""
        return _rel_diff(self.fit.y, self.case.y)


def _rel_diff(value: float, reference: float) -> float:
    return (value - reference) / abs(reference) if reference != 0 else float("nan")


def thesis_table(half_range: float = DEFAULT_HALF_RANGE, geometry: CableGeometry = CableGeometry(),
                 cases: tuple[ThesisCase, ...] = THESIS_CASES, n: int = DEFAULT_POINTS) -> list[TableRow]:
    """Fit every thesis case with the reconstructed cable law (one range and geometry for all)."""
    return [TableRow(c, fit_cubic(CableTorque(c.N, c.k, c.F0, geometry), half_range, n)) for c in cases]


def thesis_implied_basis(cases: tuple[ThesisCase, ...] = THESIS_CASES) -> FitBasis:
    """Least-squares a_k, y_k, a_f, y_f implied by the thesis's own tables (half_range = NaN).

    If the thesis fitted one cable law by one procedure, its rows lie on one such basis
    (the residuals say whether they do); comparing it with ``fit_basis`` compares the two
    procedures without knowing the thesis's range. Rows with y set by hand are left out of y.
    """
    cols = np.array([[c.N**2 * c.k, c.N * c.F0] for c in cases])
    (a_k, a_f), *_ = np.linalg.lstsq(cols, np.array([c.a for c in cases]), rcond=None)
    keep = np.array([not c.y_by_hand for c in cases])
    (y_k, y_f), *_ = np.linalg.lstsq(cols[keep], np.array([c.y for c in cases])[keep], rcond=None)
    return FitBasis(float(a_k), float(y_k), float(a_f), float(y_f), float("nan"))
