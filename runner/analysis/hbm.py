"""One-term harmonic balance of the forced Duffing form of the joint (model.md section 4).

The joint equation with a polynomial torque and Taylor (or no) gravity is

    th'' + B0 th' + c th + h th^3 = T0 cos(w t),

and the one-term trial solution th = A cos(w t - phi) balances to

    [(c - w^2) A + (3/4) h A^3]^2 + (B0 w A)^2 = T0^2.

With u = A^2 and s = w^2 this is a cubic in u for every w, so the whole amplitude-frequency
curve, its folds (jump frequencies) and the backbone w^2 = c + (3/4) h A^2 follow in closed
form, as does the curve's maximum (``peak_response``, the point thesis Ch. 5.3 reads off).
The thesis (Eqs. 3.13, 4.3) writes T0 where T0^2 belongs; that variant is kept only as
a labelled comparison (``amplitudes_thesis_form``), never as the model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Polynomial

from fmu_src.model import CableTorque, PendulumJoint, PolynomialTorque


@dataclass(frozen=True)
class DuffingCoefficients:
    """Coefficients of th'' + B0 th' + c th + h th^3 = T0 cos(w t) (all per unit inertia)."""

    c: float  # linear stiffness / I  [1/s^2]
    h: float  # cubic stiffness / I   [1/(s^2 rad^2)]
    B0: float  # damping / I          [1/s]
    T0: float  # forcing amplitude / I [rad/s^2]

    @property
    def natural_frequency(self) -> float:
        """Linear natural frequency sqrt(c) [rad/s]; requires c > 0."""
        if self.c <= 0:
            raise ValueError(f"no linear natural frequency: c = {self.c} <= 0")
        return float(np.sqrt(self.c))

    def nondimensional(self) -> tuple[float, float, float]:
        """(zeta, gamma, F) of y'' + 2 zeta y' + y + gamma y^3 = F cos(Omega tau), tau = sqrt(c) t.

        The form used by Brennan et al. (2008); frequencies scale with sqrt(c), y stays in rad.
        """
        wn = self.natural_frequency
        return self.B0 / (2.0 * wn), self.h / self.c, self.T0 / self.c


@dataclass(frozen=True)
class Fold:
    """A turning point of an amplitude-frequency curve: d(omega)/dA = 0."""

    omega: float  # rad/s
    amplitude: float  # rad


@dataclass(frozen=True)
class FrequencyResponse:
    """One-term amplitude-frequency curve sampled at given frequencies.

    Arrays have shape (n_omega, 3): up to three real positive amplitudes per frequency,
    sorted ascending and padded with NaN. ``stable`` is the slow-flow (averaging)
    stability of each one-term solution: stable where dG/d(A^2) > 0, which marks the
    middle branch between the folds as unstable (valid for B0 > 0).
    """

    omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    stable: np.ndarray

    @property
    def n_solutions(self) -> np.ndarray:
        return np.sum(np.isfinite(self.amplitude), axis=1)


@dataclass(frozen=True)
class JumpEstimate:
    """Approximate jump frequencies of a hardening Duffing oscillator [rad/s]."""

    jump_up: float  # end of the lower (non-resonant) branch, reached sweeping down
    jump_down: float  # end of the upper (resonant) branch, reached sweeping up


def duffing_coefficients(joint: PendulumJoint) -> DuffingCoefficients:
    """c, h, B0, T0 of a scalar PendulumJoint with a polynomial torque (model.md section 4).

    Gravity off: c = a/I, h = y/I. Gravity 'taylor' or 'exact': c = (a + mgl)/I and
    h = (y - mgl/6)/I, i.e. the cubic Taylor form; for 'exact' gravity this is the
    approximation the thesis's harmonic balance makes (use mhbm for the exact sin).
    """
    if isinstance(joint.torque, CableTorque):
        raise TypeError("one-term harmonic balance needs a PolynomialTorque; the cable law is not a cubic "
                        "(fit it with fit_polynomial first, or use runner.analysis.mhbm, which takes any law)")
    if not isinstance(joint.torque, PolynomialTorque):
        raise TypeError(f"one-term harmonic balance needs a PolynomialTorque, got {type(joint.torque).__name__}")
    values = (joint.inertia, joint.damping, joint.torque.a, joint.torque.y, joint.forcing.amplitude,
              joint.gravity.mass, joint.gravity.length, joint.gravity.g)
    if any(np.ndim(v) != 0 for v in values):
        raise ValueError("duffing_coefficients takes one case: array-valued (batched) parameters are not supported")
    if float(np.asarray(joint.forcing.offset)) != 0.0:
        raise ValueError("a constant torque offset breaks the symmetric one-term balance; use runner.analysis.mhbm")
    inertia = float(joint.inertia)
    mgl = float(joint.gravity.mgl)
    return DuffingCoefficients(
        c=(float(joint.torque.a) + mgl) / inertia,
        h=(float(joint.torque.y) - mgl / 6.0) / inertia,
        B0=float(joint.damping) / inertia,
        T0=abs(float(joint.forcing.amplitude)) / inertia,
    )


def _cubic_in_u(co: DuffingCoefficients, s: float, rhs: float) -> np.ndarray:
    """Coefficients (highest first) of u [(c - s) + k u]^2 + B0^2 s u - rhs = 0, k = 3h/4."""
    k, p = 0.75 * co.h, co.c - s
    return np.array([k * k, 2.0 * k * p, p * p + co.B0**2 * s, -rhs])


def _positive_real_roots(coeffs: np.ndarray, roots: np.ndarray | None = None) -> np.ndarray:
    """Real positive roots of a polynomial (leading zeros allowed), polished by Newton steps.

    ``roots``: the polynomial's ``np.roots`` when the caller has them (``frequency_response`` finds a
    whole curve's at once). The polishing runs on plain floats (Horner, what ``np.polyval`` computes,
    in the same order): called once per frequency of a curve, numpy's per-call overhead was most of a
    sweep's HBM time."""
    coeffs = np.asarray(coeffs, dtype=float)
    if coeffs.size and coeffs[0] == 0:  # np.trim_zeros only where there is a zero to trim (~50 us a call)
        coeffs = np.trim_zeros(coeffs, "f")
    if roots is None:
        roots = np.roots(coeffs)
    scale = np.maximum(1.0, np.abs(roots))
    cand = np.real(roots[np.abs(np.imag(roots)) <= 1e-7 * scale]).tolist()
    c = coeffs.tolist()
    n = len(c) - 1
    dc = [c[i] * (n - i) for i in range(n)]  # np.polyder's coefficients (the same float products)

    def horner(p: list[float], x: float) -> float:
        y = 0.0
        for pv in p:
            y = y * x + pv
        return y

    size = max(abs(v) for v in c)
    out = []
    for r in cand:
        for _ in range(3):
            d = horner(dc, r)
            if d == 0:
                break
            r = r - horner(c, r) / d
        if r > 0 and abs(horner(c, r)) <= 1e-9 * max(1.0, size * max(1.0, r) ** n):
            out.append(r)
    # np.unique(np.round(np.sort(out), 14)): rounding keeps the order, so equal neighbours are the repeats
    rounded = np.round(np.sort(np.asarray(out, dtype=float)), 14).tolist()
    return np.asarray([v for i, v in enumerate(rounded) if i == 0 or v != rounded[i - 1]], dtype=float)


def amplitudes(co: DuffingCoefficients, omega: float) -> np.ndarray:
    """All real positive one-term amplitudes A at frequency omega, ascending (1 or 3 values)."""
    s = float(omega) ** 2
    return np.sqrt(_positive_real_roots(_cubic_in_u(co, s, co.T0**2)))


def amplitudes_thesis_form(co: DuffingCoefficients, omega: float) -> np.ndarray:
    """COMPARISON ONLY: amplitudes from the thesis's Eqs. 3.13/4.3, which put T0 (not T0^2) on the right.

    Dimensionally wrong (it equals the correct curve for a forcing of sqrt(T0)); kept so
    that a report can show what the thesis's figures plotted.
    """
    s = float(omega) ** 2
    return np.sqrt(_positive_real_roots(_cubic_in_u(co, s, co.T0)))


def phase(co: DuffingCoefficients, omega: float | np.ndarray, amplitude: float | np.ndarray) -> np.ndarray:
    """Lag phi in (0, pi) of th = A cos(w t - phi) behind the forcing T0 cos(w t).

    From the balance: T0 cos(phi) = (c - w^2) A + (3/4) h A^3, T0 sin(phi) = B0 w A.
    """
    w, a = np.asarray(omega, dtype=float), np.asarray(amplitude, dtype=float)
    return np.arctan2(co.B0 * w * a, (co.c - w**2) * a + 0.75 * co.h * a**3)


def _dG_du(co: DuffingCoefficients, u: np.ndarray, s: np.ndarray) -> np.ndarray:
    """d/du of G(u, s) = u [(c - s) + k u]^2 + B0^2 s u - T0^2."""
    k, p = 0.75 * co.h, co.c - s
    return 3.0 * k * k * u * u + 4.0 * k * p * u + p * p + co.B0**2 * s


def frequency_response(co: DuffingCoefficients, omegas: np.ndarray) -> FrequencyResponse:
    """The one-term curve at every omega: amplitudes, phases and slow-flow stability."""
    omegas = np.asarray(omegas, dtype=float)
    amp = np.full((omegas.size, 3), np.nan)
    squares = [float(w) ** 2 for w in omegas]  # as ``amplitudes`` squares each omega
    cubics = [_cubic_in_u(co, s, co.T0**2) for s in squares]
    for i, (coeffs, roots) in enumerate(zip(cubics, _roots_of_cubics(cubics))):
        found = np.sqrt(_positive_real_roots(coeffs, roots))
        amp[i, : found.size] = found[:3]
    ph = phase(co, omegas[:, None], amp)
    with np.errstate(invalid="ignore"):
        stable = _dG_du(co, amp**2, omegas[:, None] ** 2) > 0
    return FrequencyResponse(omega=omegas, amplitude=amp, phase=ph, stable=stable & np.isfinite(amp))


def _roots_of_cubics(cubics: list[np.ndarray]) -> list[np.ndarray | None]:
    """``np.roots`` of each cubic, with one eigenvalue call for all: the companion matrices np.roots
    builds, stacked (LAPACK's geev on each, as np.roots calls it). None where np.roots would trim a
    coefficient first (a zero leading or trailing one): that cubic goes through np.roots itself."""
    if not cubics:
        return []
    p = np.array(cubics)
    plain = (p[:, 0] != 0) & (p[:, -1] != 0)
    out: list[np.ndarray | None] = [None] * len(cubics)
    if plain.any():
        q = p[plain]
        companion = np.zeros((q.shape[0], 3, 3))
        companion[:, 1, 0] = companion[:, 2, 1] = 1.0
        companion[:, 0, :] = -q[:, 1:] / q[:, :1]
        for i, r in zip(np.flatnonzero(plain), np.linalg.eigvals(companion)):
            out[i] = r
    return out


def backbone(co: DuffingCoefficients, amplitude: float | np.ndarray) -> np.ndarray:
    """Free-vibration frequency of the one-term balance: w = sqrt(c + (3/4) h A^2) (NaN where negative)."""
    w2 = co.c + 0.75 * co.h * np.asarray(amplitude, dtype=float) ** 2
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.where(w2 >= 0, w2, np.nan))


def fold_points(co: DuffingCoefficients) -> list[Fold]:
    """Turning points of the one-term curve, ascending in omega.

    A fold is a double root u = A^2 of the cubic G(u; s) = 0, s = w^2: the cubic's
    discriminant, a degree-6 polynomial in s, vanishes there. Its positive roots are found
    with numpy and each (u, s) is then polished by Newton on G = dG/du = 0, which brings
    the frequency to rounding accuracy (|d omega| < 1e-12 relative in practice).
    """
    if co.h == 0.0:
        return []
    k = 0.75 * co.h
    s = Polynomial([0.0, 1.0])
    p = co.c - s
    a, b, cc, d = Polynomial([k * k]), 2.0 * k * p, p * p + co.B0**2 * s, Polynomial([-co.T0**2])
    disc = 18 * a * b * cc * d - 4 * b**3 * d + b**2 * cc**2 - 4 * a * cc**3 - 27 * a**2 * d**2
    folds = []
    for s_root in _positive_real_roots(disc.coef[::-1]):
        # The double root is a root of dG/du = 3k^2 u^2 + 2 b u + cc; take the one on G = 0.
        bq, cq = 2.0 * 2.0 * k * (co.c - s_root), (co.c - s_root) ** 2 + co.B0**2 * s_root
        cand = np.real(np.roots([3.0 * k * k, bq, cq]))
        cand = cand[cand > 0]
        if cand.size == 0:
            continue
        g = np.array([np.polyval(_cubic_in_u(co, s_root, co.T0**2), u) for u in cand])
        u, s_val = float(cand[np.argmin(np.abs(g))]), float(s_root)
        u, s_val = _polish_fold(co, u, s_val)
        if u > 0 and s_val > 0:
            folds.append(Fold(omega=float(np.sqrt(s_val)), amplitude=float(np.sqrt(u))))
    return sorted(folds, key=lambda f: f.omega)


def _polish_fold(co: DuffingCoefficients, u: float, s: float, iterations: int = 20) -> tuple[float, float]:
    """Newton on G(u, s) = 0, dG/du(u, s) = 0 with the analytic 2x2 Jacobian."""
    k = 0.75 * co.h
    b2 = co.B0**2
    for _ in range(iterations):
        p = co.c - s
        q = p + k * u
        g = u * q * q + b2 * s * u - co.T0**2
        gu = q * q + 2.0 * k * u * q + b2 * s
        gs = -2.0 * u * q + b2 * u
        guu = 4.0 * k * q + 2.0 * k * k * u
        gus = -2.0 * q - 2.0 * k * u + b2
        jac = np.array([[gu, gs], [guu, gus]])
        step = np.linalg.solve(jac, -np.array([g, gu]))
        u, s = u + step[0], s + step[1]
        if abs(step[0]) <= 1e-15 * max(1.0, abs(u)) and abs(step[1]) <= 1e-15 * max(1.0, abs(s)):
            break
    return float(u), float(s)


def brennan_jump_frequencies(co: DuffingCoefficients) -> JumpEstimate:
    """Approximate jump frequencies of a lightly damped hardening Duffing oscillator.

    After Brennan, Kovacic, Carrella and Waters (2008), "On the jump-up and jump-down
    frequencies of the Duffing oscillator", J. Sound Vib. 318, 1250-1261, in their form
    y'' + 2 zeta y' + y + gamma y^3 = F cos(Omega tau):

    - jump-down (upper branch ends, sweeping up): the peak lies on the backbone
      Omega^2 = 1 + (3/4) gamma Y^2 with the linear peak Y = F / (2 zeta Omega), so
      Omega_d^2 = [1 + sqrt(1 + 3 gamma F^2 / (4 zeta^2))] / 2;
    - jump-up (lower branch ends, sweeping down): the fold of the undamped curve,
      Omega_u^2 = 1 + (3/2)^(4/3) (gamma F^2)^(1/3), independent of damping.

    Accuracy: the paper presents these as approximations for light damping. Its text could
    not be retrieved in this environment, so its own accuracy statement is not quoted
    here; the expressions are re-derived under the paper's assumptions (light damping,
    peak on the backbone, jump-up at the undamped fold). Measured against the exact
    one-term folds (``fold_points``), for gamma F^2 in [0.01, 1]: the jump-up error is
    O(zeta^2) (1.6e-3 relative at zeta = 0.02, 1e-4 at 0.005), the jump-down error
    O(zeta^3) (< 1e-4 at zeta = 0.02); tests/test_hbm.py holds them to 1 % for
    zeta <= 0.02 and checks the error order.
    Returned in rad/s of the dimensional equation.
    """
    if co.h <= 0:
        raise ValueError("Brennan et al.'s jump formulas are for the hardening Duffing oscillator (h > 0)")
    zeta, gamma, force = co.nondimensional()
    if zeta <= 0:
        raise ValueError("the jump-down estimate needs damping B0 > 0")
    wn = co.natural_frequency
    omega_d = np.sqrt(0.5 * (1.0 + np.sqrt(1.0 + 3.0 * gamma * force**2 / (4.0 * zeta**2))))
    omega_u = np.sqrt(1.0 + 1.5 ** (4.0 / 3.0) * (gamma * force**2) ** (1.0 / 3.0))
    return JumpEstimate(jump_up=float(wn * omega_u), jump_down=float(wn * omega_d))


def peak_response(co: DuffingCoefficients) -> Fold:
    """The largest one-term amplitude over all frequencies and the frequency where it occurs.

    Where A is largest, dA/dw = 0, i.e. dG/ds = 0 on G(u, s) = 0: u [B0^2 - 2 q] = 0 with
    q = (c - s) + (3/4) h u, so q = B0^2 / 2. The peak therefore lies slightly off the backbone
    (q = 0), as the linear peak lies at w^2 = c - B0^2/2; substituting gives
    (3/4) h B0^2 u^2 + B0^2 (c - B0^2/4) u - T0^2 = 0. This is what thesis Ch. 5.3 reads off its
    curve ("the maximum amplitude and corresponding frequency"). A softening curve that
    never closes (no positive root, or s <= 0) has no finite peak: ValueError.
    """
    if co.B0 <= 0:
        raise ValueError("an undamped response has no finite peak")
    k = 0.75 * co.h
    roots = _positive_real_roots(np.array([k * co.B0**2, co.B0**2 * (co.c - co.B0**2 / 4.0), -co.T0**2]))
    peaks = [(u, co.c + k * u - co.B0**2 / 2.0) for u in roots]
    peaks = [(u, s) for u, s in peaks if s > 0]
    if not peaks:
        raise ValueError("the one-term curve has no finite amplitude peak (a softening curve that does not close)")
    u, s = min(peaks)  # the resonance reached from small amplitudes
    return Fold(omega=float(np.sqrt(s)), amplitude=float(np.sqrt(u)))
