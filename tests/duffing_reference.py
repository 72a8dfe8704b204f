"""An independent reference for forced Duffing oscillators x'' + B x' + A x + Y x^3 = F cos(w t) (+ gamma):
the right-hand side written out here and integrated by scipy's DOP853 at rtol 1e-11, with its variational
equation; nothing of the project's integrators, shooting or harmonic balance is used."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

RTOL, ATOL = 1e-11, 1e-13


def duffing_rhs(w: float, B: float, A: float, Y: float, F: float):
    """The state equation with the fundamental matrix appended: z = (x, v, m11, m12, m21, m22)."""
    def rhs(t, z):
        x, v = z[0], z[1]
        k = A + 3 * Y * x * x
        m = z[2:].reshape(2, 2)
        return np.concatenate([[v, F * np.cos(w * t) - B * v - A * x - Y * x**3],
                               np.array([m[1], -k * m[0] - B * m[1]]).ravel()])
    return rhs


def period_map(p: np.ndarray, w: float, B: float, A: float, Y: float, F: float) -> tuple[np.ndarray, np.ndarray]:
    """Phi(P) after one forcing period from the stroboscopic point P (phase 0), and DPhi."""
    sol = solve_ivp(duffing_rhs(w, B, A, Y, F), (0.0, 2 * np.pi / w), np.concatenate([p, np.eye(2).ravel()]),
                    method="DOP853", rtol=RTOL, atol=ATOL)
    return sol.y[:2, -1], sol.y[2:, -1].reshape(2, 2)


def closed_orbit(p: np.ndarray, w: float, B: float, A: float, Y: float, F: float) -> np.ndarray:
    """The period-1 orbit through the stroboscopic point next to p: Newton with the variational DPhi."""
    p = np.array(p, dtype=float)
    for _ in range(30):
        phi, jac = period_map(p, w, B, A, Y, F)
        step = np.linalg.solve(jac - np.eye(2), p - phi)
        p = p + step
        if np.linalg.norm(step) <= 1e-13 * max(1.0, np.linalg.norm(p)):
            return p
    raise AssertionError("the reference orbit did not close")


def orbit_samples(p: np.ndarray, w: float, B: float, A: float, Y: float, F: float, n: int = 4096) -> np.ndarray:
    """x(t) of the orbit through p at n equally spaced times of one period (dense DOP853 output)."""
    t = 2 * np.pi / w * np.arange(n) / n
    sol = solve_ivp(lambda s, y: duffing_rhs(w, B, A, Y, F)(s, np.concatenate([y, np.zeros(4)]))[:2],
                    (0.0, 2 * np.pi / w), p, method="DOP853", rtol=RTOL, atol=ATOL, t_eval=t)
    return sol.y[0]


def half_peak_to_peak(p: np.ndarray, w: float, B: float, A: float, Y: float, F: float) -> float:
    x = orbit_samples(p, w, B, A, Y, F)
    return 0.5 * float(np.ptp(x))


def first_harmonic(p: np.ndarray, w: float, B: float, A: float, Y: float, F: float) -> float:
    x = orbit_samples(p, w, B, A, Y, F)
    return 2.0 * float(abs(np.fft.rfft(x)[1])) / x.size
