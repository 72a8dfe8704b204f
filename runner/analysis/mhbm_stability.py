"""Floquet stability of multi-harmonic-balance orbits, and where and how a continued branch loses it.

Two routes to the multipliers of a balanced orbit x(tau) of x'' + B0 x' + f(x) = F(t), tau = w t:

- **Hill's method** (``hill_multipliers``), no time integration: a perturbation
  dx = exp(s tau) p(tau), p 2 pi-periodic in the same truncated Fourier basis, satisfies the
  quadratic eigenproblem (w^2 s^2 + s (2 w^2 D + B0 w) + dR/dz) q = 0, where dR/dz is the
  balance's own Jacobian (w^2 D^2 + B0 w D + P diag(f'(x)) E). Of its 2(2H+1) exponents the
  ones in the central strip |Im s| <= 1/2 are the physical ones (the others are copies
  shifted by integers, less accurate towards the truncation edge); the multiplier of
  largest modulus is exp(2 pi s) of the central exponent with the largest real part, and
  the other follows from Liouville's formula, mu1 mu2 = exp(-B0 T) (one degree of freedom).
- **Monodromy of the time-domain orbit** (``shooting_multipliers``): Newton shooting on the
  period map from the balanced orbit's initial point, the map and its variational equation
  integrated by scipy's DOP853 at tight tolerances; this checks the truncation as well.

How a branch can lose stability, read from the critical multiplier where it leaves the
unit circle: through +1 at a turning point in w (a **fold**, saddle-node) or away from one (a
**branch point**, e.g. symmetry breaking); through -1 (**period doubling**); as a complex pair
(**Neimark-Sacker**). With positive damping a one-degree-of-freedom oscillator cannot have
the last: a complex pair has |mu|^2 = mu1 mu2 = exp(-B0 T) < 1. ``stability_changes`` walks a
``mhbm.Branch`` and locates each change by a root of log|mu_max| along the branch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from fmu_src.model import PendulumJoint, restoring, tangent_stiffness

from .forced.phase_integration import TWO_PI
from .mhbm import Branch, ChordCurve, HarmonicBalance

STRIP = 0.5 + 1e-6  # |Im s| of the central strip of Hill exponents (period doubling sits on its edge, 1/2)
REAL = 1e-6  # a multiplier counts as real when |arg mu| or |pi - arg mu| is below this [rad]


def hill_multipliers(hb: HarmonicBalance, z: np.ndarray, w: float) -> np.ndarray:
    """The two Floquet multipliers (largest modulus first) of the balanced orbit z at w, by Hill's method."""
    n = hb.n
    jz, _ = hb.jacobian(np.asarray(z, float), float(w))
    m1 = 2.0 * w * w * hb.D + hb.B0 * w * np.eye(n)
    companion = np.block([[np.zeros((n, n)), np.eye(n)], [-jz / (w * w), -m1 / (w * w)]])
    s = np.linalg.eigvals(companion)
    central = s[np.abs(s.imag) <= STRIP]
    if central.size == 0:
        raise ArithmeticError("Hill's method found no exponent in the central strip")
    lead = central[np.argmax(central.real)]
    mu = np.exp(TWO_PI * lead)
    mu = _snap_real(mu)
    product = np.exp(-hb.B0 * TWO_PI / w)  # Liouville: det of the monodromy matrix
    return np.array([mu, product / mu])


def _snap_real(mu: complex) -> complex:
    """A multiplier whose exponent lies on the real axis or the strip's edge is real (+ or -)."""
    arg = np.angle(mu)
    if abs(arg) < REAL:
        return complex(abs(mu), 0.0)
    if abs(abs(arg) - np.pi) < REAL:
        return complex(-abs(mu), 0.0)
    return complex(mu)


@dataclass(frozen=True)
class ShotOrbit:
    """The time-domain periodic orbit next to a balanced one, with its monodromy multipliers."""

    state: np.ndarray  # (x, x') at t = 0 (forcing phase 0)
    multipliers: np.ndarray  # (2,) complex, largest modulus first
    converged: bool
    distance: float  # |state - balanced initial point| / amplitude: the truncation's error in the start


def shooting_multipliers(joint: PendulumJoint, hb: HarmonicBalance, z: np.ndarray, w: float, rtol: float = 1e-11,
                         atol: float = 1e-13, tol: float = 1e-10, max_iter: int = 20) -> ShotOrbit:
    """Newton shooting from the balanced orbit's initial point; the monodromy by DOP853 with the variational equation.

    ``joint`` is the scalar joint the balance was built from; its restoring law and tangent
    stiffness (per unit inertia) give the right-hand side, the forcing is taken at frequency w.
    """
    inertia, forcing = float(joint.inertia), joint.forcing
    amp, phase, offset = float(forcing.amplitude), float(forcing.phase), float(forcing.offset)
    b0 = float(joint.damping) / inertia

    def rhs(t, y):
        x, v = y[0], y[1]
        k = float(tangent_stiffness(joint, np.array(x)))
        m = y[2:].reshape(2, 2)
        acc = (amp * np.cos(w * t + phase) + offset) / inertia - b0 * v - float(restoring(joint, np.array(x)))
        dm = np.array([m[1], -k * m[0] - b0 * m[1]])
        return np.concatenate([[v, acc], dm.ravel()])

    def period_map(p):
        sol = solve_ivp(rhs, (0.0, TWO_PI / w), np.concatenate([p, np.eye(2).ravel()]), method="DOP853",
                        rtol=rtol, atol=atol)
        return sol.y[:2, -1], sol.y[2:, -1].reshape(2, 2)

    e0 = hb.basis(np.array(0.0))
    start = np.array([e0 @ z, w * (e0 @ (hb.D @ z))])
    scale = max(float(0.5 * np.ptp(hb.signal(z))), 1e-12)
    p, converged = start.copy(), False
    for _ in range(max_iter):
        phi, mono = period_map(p)
        residual = phi - p
        if np.linalg.norm(residual) <= tol * scale:
            converged = True
            break
        p = p + np.linalg.solve(mono - np.eye(2), -residual)
    _, mono = period_map(p)
    mu = np.linalg.eigvals(mono)
    mu = mu[np.argsort(-np.abs(mu))]
    return ShotOrbit(state=p, multipliers=mu, converged=converged, distance=float(np.linalg.norm(p - start) / scale))


@dataclass(frozen=True)
class StabilityChange:
    """Where a branch's orbits change stability, and how."""

    omega: float  # rad/s
    amplitude: float  # half peak-to-peak of x at the change [rad]
    kind: str  # "fold", "branch point", "period doubling" or "Neimark-Sacker"
    multiplier: complex  # the critical multiplier at the change (|mu| = 1)
    loses: bool  # True: the orbits are stable before the change and unstable after it, in the branch's order
    index: int  # the branch point before the change


def critical_kind(mu: complex, turning: bool) -> str:
    """The name of a stability change from its critical multiplier; ``turning``: w turns there (a fold)."""
    arg = abs(np.angle(mu))
    if arg < 1e-3:
        return "fold" if turning else "branch point"
    if abs(arg - np.pi) < 1e-3:
        return "period doubling"
    return "Neimark-Sacker"


def stability_changes(joint: PendulumJoint, branch: Branch, n_time: int | None = None) -> list[StabilityChange]:
    """Each change of stability along a continued branch (Hill multipliers), located by a root along the branch.

    Points separated by a continuation gap (``branch.gaps``) are not joined. Each change is
    refined between its two branch points on the curve parametrised by the chord (as the
    folds are), to the root of log|mu_max|; a change through +1 between two points where w
    turns is a fold.
    """
    hb = HarmonicBalance(joint, branch.harmonics, n_time)
    X = np.column_stack([branch.coefficients, branch.omega])
    lead = np.array([hill_multipliers(hb, x[:-1], x[-1])[0] for x in X])
    growth = np.log(np.abs(lead))  # > 0: unstable
    starts = set(branch.segment_starts)
    out: list[StabilityChange] = []
    for i in np.flatnonzero(np.diff(np.sign(growth)) != 0):
        if i + 1 in starts or growth[i] == 0.0:
            continue
        curve = ChordCurve(hb, X[i], X[i + 1])

        def g(sigma):
            x = curve.point(sigma)
            return float(np.log(abs(hill_multipliers(hb, x[:-1], x[-1])[0])))

        sigma = brentq(g, curve.s1, curve.s2, xtol=1e-14, rtol=4 * np.finfo(float).eps, maxiter=200)
        x = curve.point(sigma)
        mu = hill_multipliers(hb, x[:-1], x[-1])[0]
        turning = bool(np.sign(branch.tangent_omega[i]) != np.sign(branch.tangent_omega[i + 1]))
        out.append(StabilityChange(omega=float(x[-1]), amplitude=float(0.5 * np.ptp(hb.signal(x[:-1]))),
                                   kind=critical_kind(mu, turning), multiplier=complex(mu),
                                   loses=bool(growth[i] < 0 < growth[i + 1]), index=int(i)))
    return out
