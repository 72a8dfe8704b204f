"""Multi-harmonic balance with pseudo-arclength continuation for x'' + B0 x' + f(x) = T0 cos(w t + phase) + offset.

The restoring function comes from a PendulumJoint, f = (tau(x) + G(x)) / I, so the exact
sin of gravity and the cable law work as well as the polynomial. The response is the
truncated Fourier series x(tau) = a0 + sum_k (a_k cos k tau + b_k sin k tau), tau = w t.
The nonlinear term is balanced by alternating frequency/time (AFT): x on N time samples,
f(x) there, projected back by the discrete Fourier transform (exact for the cubic when
N > 4H; N = 2^ceil(log2(16 H)) >= 64 by default). The Jacobian is analytic:
P diag(f'(x)) E for the nonlinear part.

Branches are followed in w by pseudo-arclength continuation (predictor along the
tangent, Newton corrector on the arclength plane), so they pass turning points in both
sweep directions. Each point's stability comes from its Floquet multipliers: the
variational equation dx'' + B0 dx' + f'(x(t)) dx = 0 about the balanced solution,
integrated over one period with batched RK4. Folds are sign changes of the tangent's
w-component, refined to rounding accuracy by a bracketed root of dw/dsigma on the
curve parametrised by sigma = l . z.

The backbone (free, undamped oscillation) is balanced the same way with a cosine series and
the frequency as unknown (``backbone_branch``); ``free_frequency`` gives the exact frequency
of that oscillation from the energy integral, the independent reference for both.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from fmu_src.model import PendulumJoint, restoring, tangent_stiffness

from ..backends.base import check_deadline
from .forced.phase_integration import TWO_PI, rk4_phase_steps
from .hbm import Fold


class HarmonicBalance:
    """The balance equations R(z, w) = 0 of one scalar PendulumJoint with H harmonics.

    z = [a0, a1, b1, ..., aH, bH]; everything per unit inertia.
    """

    def __init__(self, joint: PendulumJoint, harmonics: int = 5, n_time: int | None = None):
        if harmonics < 1:
            raise ValueError("harmonics must be >= 1")
        self.joint = joint
        self.H = int(harmonics)
        self.n = 2 * self.H + 1
        self.n_time = int(n_time) if n_time else int(max(64, 2 ** int(np.ceil(np.log2(16 * self.H)))))
        if self.n_time <= 4 * self.H:
            raise ValueError("n_time must exceed 4 H (aliasing of the cubic term)")
        tau = TWO_PI * np.arange(self.n_time) / self.n_time
        self.E = self.basis(tau)
        self.P = np.linalg.pinv(self.E)  # exact DFT projection for uniform samples
        k = np.arange(1, self.H + 1)
        self.D = np.zeros((self.n, self.n))  # d/dtau in coefficient space
        self.D[2 * k - 1, 2 * k] = k
        self.D[2 * k, 2 * k - 1] = -k
        self.D2 = self.D @ self.D
        self.B0 = float(joint.damping) / float(joint.inertia)
        f = joint.forcing
        self.F = np.zeros(self.n)
        self.F[0] = float(f.offset) / float(joint.inertia)
        self.F[1] = float(f.amplitude) * np.cos(float(f.phase)) / float(joint.inertia)
        self.F[2] = -float(f.amplitude) * np.sin(float(f.phase)) / float(joint.inertia)

    def basis(self, tau: np.ndarray) -> np.ndarray:
        """Rows [1, cos tau, sin tau, ..., cos H tau, sin H tau] at each tau."""
        tau = np.asarray(tau, dtype=float)
        k = np.arange(1, self.H + 1)
        E = np.empty(tau.shape + (self.n,))
        E[..., 0] = 1.0
        E[..., 1::2] = np.cos(tau[..., None] * k)
        E[..., 2::2] = np.sin(tau[..., None] * k)
        return E

    def residual(self, z: np.ndarray, w: float, x: np.ndarray | None = None) -> np.ndarray:
        x = self.E @ z if x is None else x
        return (w * w) * (self.D2 @ z) + self.B0 * w * (self.D @ z) + self.P @ restoring(self.joint, x) - self.F

    def jacobian(self, z: np.ndarray, w: float, x: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(dR/dz, dR/dw); ``x``: ``E @ z`` where the caller has it (a Newton step's residual computed it)."""
        x = self.E @ z if x is None else x
        jz = (w * w) * self.D2 + self.B0 * w * self.D + self.P @ (tangent_stiffness(self.joint, x)[:, None] * self.E)
        jw = 2.0 * w * (self.D2 @ z) + self.B0 * (self.D @ z)
        return jz, jw

    def linear_guess(self, w: float) -> np.ndarray:
        """The linearised response at w (stiffness f'(0)), used to start Newton."""
        k0 = float(tangent_stiffness(self.joint, np.array(0.0)))
        z = np.zeros(self.n)
        x1 = (self.F[1] - 1j * self.F[2]) / (k0 - w * w + 1j * self.B0 * w)
        z[0] = self.F[0] / k0 if k0 != 0 else 0.0
        z[1], z[2] = x1.real, -x1.imag
        return z

    def solve(self, w: float, guess: np.ndarray | None = None, tol: float = 1e-12, max_iter: int = 50) -> np.ndarray:
        """One balanced solution at fixed w by Newton with the analytic Jacobian.

        Without a guess, a homotopy in the forcing amplitude (10 stages) starts from the linear response.
        """
        if guess is not None:
            z = np.array(guess, dtype=float)
            for _ in range(max_iter):
                x = self.E @ z
                step = np.linalg.solve(self.jacobian(z, w, x)[0], -self.residual(z, w, x))
                z = z + step
                if not np.all(np.isfinite(z)):
                    break
                if np.linalg.norm(step) <= tol * max(1.0, np.linalg.norm(z)):
                    return z
            raise RuntimeError(f"harmonic balance did not converge at w = {w}")
        F_full, z = self.F.copy(), None
        try:
            for lam in np.linspace(0.1, 1.0, 10):
                self.F = lam * F_full
                z = self.solve(w, self.linear_guess(w) if z is None else z, tol)
        finally:
            self.F = F_full
        return z

    def signal(self, z: np.ndarray, n_samples: int = 2048) -> np.ndarray:
        """x(tau) over one period on n_samples points; z may be (..., n)."""
        tau = TWO_PI * np.arange(n_samples) / n_samples
        return np.asarray(z) @ self.basis(tau).T

    def floquet_multipliers(self, z: np.ndarray, w: np.ndarray, steps: int = 256) -> np.ndarray:
        """Floquet multipliers (..., 2) of the balanced solutions z (m, n) at frequencies w (m,).

        Integrates dPhi/dtau = A(tau) Phi / w, A = [[0, 1], [-f'(x(tau)), -B0]], over
        tau in [0, 2 pi] for all m points at once. Liouville: det = exp(-B0 T) exactly.
        """
        z = np.atleast_2d(z)
        w = np.atleast_1d(np.asarray(w, dtype=float))
        m = z.shape[0]
        phi = np.zeros((4, m))
        phi[0] = phi[3] = 1.0  # columns (dx, dv) of the identity: [x1, v1, x2, v2]

        h = TWO_PI / steps
        # The basis at every RK4 stage phase (i h, i h + h/2, i h + h, as rk4_step forms them), in one call:
        # one call per stage cost most of this method; the rows are the values basis(tau) gives one at a time.
        stage = [tau for i in range(steps) for tau in (i * h, i * h + 0.5 * h, i * h + h)]
        rows = {tau: k for k, tau in enumerate(stage)}
        table = self.basis(np.array(stage))

        def rhs(tau, y):
            row = rows.get(tau)
            x = z @ (table[row] if row is not None else self.basis(np.array(tau))).T
            k = tangent_stiffness(self.joint, x)
            out = np.empty_like(y)
            for c in (0, 2):
                out[c] = y[c + 1] / w
                out[c + 1] = (-k * y[c] - self.B0 * y[c + 1]) / w
            return out

        phi = rk4_phase_steps(rhs, phi, steps, h)
        mono = np.stack([np.stack([phi[0], phi[2]], -1), np.stack([phi[1], phi[3]], -1)], -2)  # (m, 2, 2)
        return np.linalg.eigvals(mono)


@dataclass(frozen=True)
class Branch:
    """A continued branch of periodic solutions."""

    omega: np.ndarray  # (n,) rad/s
    coefficients: np.ndarray  # (n, 2H+1): a0, a1, b1, ..., aH, bH
    amplitude: np.ndarray  # half peak-to-peak of x(t)
    first_harmonic: np.ndarray  # sqrt(a1^2 + b1^2)
    phase: np.ndarray  # lag of the first harmonic behind the forcing, atan2(b1, a1) (forcing phase 0)
    stable: np.ndarray  # all Floquet multipliers inside the unit circle
    multipliers: np.ndarray  # (n, 2) complex
    tangent_omega: np.ndarray  # w-component of the unit tangent (scaled variables)
    folds: list[Fold]
    harmonics: int
    stopped: str  # why the continuation ended
    # frequencies [rad/s] where Newton failed (the step fell below ds_min, or no start) and the continuation was
    # restarted past them; the points on either side of a gap are not joined (no fold is read across one)
    gaps: tuple[float, ...] = ()
    segment_starts: tuple[int, ...] = ()  # indices of the points where the continuation restarted after a gap

    @property
    def restarts(self) -> tuple[float, ...]:
        """The frequencies [rad/s] where the continuation took up the branch again after each gap."""
        return tuple(float(self.omega[i]) for i in self.segment_starts)


def continue_branch(joint: PendulumJoint, omega_start: float, omega_end: float, harmonics: int = 5,
                    n_time: int | None = None, ds: float = 0.01, ds_min: float = 1e-7, ds_max: float = 0.05,
                    amplitude_scale: float = 1.0, max_points: int = 5000, max_amplitude: float = np.inf,
                    stability: bool = True, floquet_steps: int = 256, newton_tol: float = 1e-11,
                    gap_step: float = 0.01, max_gaps: int = 8) -> Branch:
    """Follow the periodic solutions from omega_start towards omega_end through any turning points.

    Arclength is measured in scaled variables (z / amplitude_scale, w / |omega_end - omega_start|),
    so ds is a fraction of the frequency span. The branch ends when w leaves the interval
    between the two frequencies or the amplitude exceeds ``max_amplitude`` (e.g. escape over a
    softening barrier). Where Newton fails (the step falls below ds_min) the frequency is
    recorded in ``gaps`` and the continuation restarts ``gap_step`` of the span further on
    in its direction of travel (at most ``max_gaps`` times), so one bad frequency does not
    end the branch.
    """
    hb = HarmonicBalance(joint, harmonics, n_time)
    span = abs(omega_end - omega_start)
    if span == 0:
        raise ValueError("omega_start and omega_end must differ")
    scale = np.concatenate([np.full(hb.n, float(amplitude_scale)), [span]])
    lo, hi = sorted((omega_start, omega_end))
    direction = np.sign(omega_end - omega_start)
    gaps: list[float] = []
    breaks: set[int] = set()  # indices of points that start a new segment after a gap

    start = _restart(hb, omega_start, None, direction, span, lo, hi, gaps, max_gaps)
    if start is None:
        raise RuntimeError(f"harmonic balance found no solution from w = {omega_start} to {omega_end} "
                           f"(tried {len(gaps)} frequencies)")
    Y = np.concatenate([start[0], [start[1]]]) / scale
    tangent = _tangent(hb, Y, scale, None, direction)
    points, tangents = [Y], [tangent]
    stopped = "max_points"
    ds0 = ds
    while len(points) < max_points:
        check_deadline(len(points), "continuation point", "")  # the case's time limit
        Y_new = _correct(hb, Y + ds * tangent, tangent, scale, newton_tol)
        if Y_new is None:
            ds *= 0.5
            if ds < ds_min:  # a gap: record it and restart the continuation past it, in its direction of travel
                w_fail = float(Y[-1] * scale[-1])
                gaps.append(w_fail)
                heading = np.sign(tangent[-1]) or direction
                restart = _restart(hb, w_fail + heading * gap_step * span, Y[:-1] * scale[:-1], heading, span,
                                   lo, hi, gaps, max_gaps)
                if restart is None:
                    stopped = "step below ds_min"
                    break
                Y = np.concatenate([restart[0], [restart[1]]]) / scale
                tangent = _tangent(hb, Y, scale, np.eye(Y.size)[-1] * heading, heading)
                breaks.add(len(points))
                points.append(Y)
                tangents.append(tangent)
                ds = ds0
            continue
        Y_new, iters = Y_new
        t_new = _tangent(hb, Y_new, scale, tangent, direction)
        Y, tangent = Y_new, t_new
        points.append(Y)
        tangents.append(tangent)
        ds = min(ds_max, ds * 1.5) if iters <= 3 else (ds * 0.7 if iters >= 6 else ds)
        w = Y[-1] * scale[-1]
        if w < lo - 1e-12 * span or w > hi + 1e-12 * span:
            stopped = "left the frequency interval"
            break
        if np.max(np.abs(hb.signal(Y[:-1] * scale[:-1], 256))) > max_amplitude:
            stopped = "amplitude above max_amplitude"
            break

    arr = np.array(points) * scale
    tan = np.array(tangents)
    z, w = arr[:, :-1], arr[:, -1]
    folds = [_refine_fold(hb, arr[i], arr[i + 1]) for i in np.nonzero(np.diff(np.sign(tan[:, -1])) != 0)[0]
             if i + 1 not in breaks]
    if stability:
        mult = hb.floquet_multipliers(z, w, floquet_steps)
        stable = np.max(np.abs(mult), axis=1) < 1.0
    else:
        mult = np.full((w.size, 2), np.nan + 0j)
        stable = np.zeros(w.size, dtype=bool)
    return Branch(omega=w, coefficients=z, amplitude=0.5 * np.ptp(hb.signal(z), axis=1),
                  first_harmonic=np.hypot(z[:, 1], z[:, 2]), phase=np.arctan2(z[:, 2], z[:, 1]), stable=stable,
                  multipliers=mult, tangent_omega=tan[:, -1], folds=folds, harmonics=hb.H, stopped=stopped,
                  gaps=tuple(gaps), segment_starts=tuple(sorted(breaks)))


def _restart(hb: HarmonicBalance, w: float, guess: np.ndarray | None, heading: float, span: float, lo: float,
             hi: float, gaps: list[float], max_gaps: int) -> tuple[np.ndarray, float] | None:
    """A balanced solution at w, or further on in the heading's direction (each failed frequency is a gap).

    Newton from ``guess`` first (the last point before the gap: the same branch), then the
    homotopy from the linear response. None once w leaves [lo, hi] or ``max_gaps`` are used.
    """
    step = abs(w - gaps[-1]) if gaps else 0.01 * span
    while lo - 1e-12 * span <= w <= hi + 1e-12 * span and len(gaps) <= max_gaps:
        for g in ([guess] if guess is not None else []) + [None]:
            try:
                z = hb.solve(w, g)
            except (RuntimeError, np.linalg.LinAlgError):
                continue
            if np.all(np.isfinite(z)):
                return z, float(w)
        gaps.append(float(w))
        w += heading * max(step, 0.01 * span)
    return None


def _augmented_jacobian(hb: HarmonicBalance, Y: np.ndarray, scale: np.ndarray, X: np.ndarray | None = None,
                        x: np.ndarray | None = None) -> np.ndarray:
    """d R / d Y (scaled unknowns); ``X = Y * scale`` and ``x = E @ X[:-1]`` where the caller has them."""
    X = Y * scale if X is None else X
    jz, jw = hb.jacobian(X[:-1], X[-1], x)
    return np.column_stack([jz, jw]) * scale


def _tangent(hb, Y, scale, previous, direction) -> np.ndarray:
    J = _augmented_jacobian(hb, Y, scale)
    ref = previous if previous is not None else np.eye(J.shape[1])[-1] * direction
    t = np.linalg.solve(np.vstack([J, ref]), np.concatenate([np.zeros(J.shape[0]), [1.0]]))
    t /= np.linalg.norm(t)
    return t if t @ ref > 0 else -t


def _correct(hb, Y_pred, tangent, scale, tol, max_iter: int = 10):
    """Newton on R(Y) = 0 and tangent . (Y - Y_pred) = 0; returns (Y, iterations) or None."""
    Y = Y_pred.copy()
    for it in range(1, max_iter + 1):
        X = Y * scale
        x = hb.E @ X[:-1]  # the signal, once for the residual and the Jacobian (each computed it)
        r = np.concatenate([hb.residual(X[:-1], X[-1], x), [tangent @ (Y - Y_pred)]])
        J = np.vstack([_augmented_jacobian(hb, Y, scale, X, x), tangent])
        try:
            step = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            return None
        Y = Y + step
        if not np.all(np.isfinite(Y)):
            return None
        if np.linalg.norm(step) <= tol * max(1.0, np.linalg.norm(Y)):
            return Y, it
    return None


class ChordCurve:
    """The branch between two of its points X1, X2 = (z, w), parametrised by sigma = l . z (l: the chord in z).

    ``point(sigma)`` is the balanced solution on the plane l . z = sigma (Newton from the chord's
    interpolate), so a scalar along the branch (dw/dsigma for a fold, a Floquet multiplier for
    a loss of stability) can be root-found in sigma between s1 = l . z1 and s2 = l . z2.
    """

    def __init__(self, hb: HarmonicBalance, X1: np.ndarray, X2: np.ndarray):
        self.hb, self.X1, self.X2 = hb, np.asarray(X1, float), np.asarray(X2, float)
        l = self.X2[:-1] - self.X1[:-1]
        self.l = l / np.linalg.norm(l)
        self.s1, self.s2 = float(self.l @ self.X1[:-1]), float(self.l @ self.X2[:-1])

    def _system(self, X: np.ndarray) -> np.ndarray:
        jz, jw = self.hb.jacobian(X[:-1], X[-1])
        return np.vstack([np.column_stack([jz, jw]), np.concatenate([self.l, [0.0]])])

    def point(self, sigma: float) -> np.ndarray:
        lam = (sigma - self.s1) / (self.s2 - self.s1)
        X = (1 - lam) * self.X1 + lam * self.X2
        for _ in range(50):
            r = np.concatenate([self.hb.residual(X[:-1], X[-1]), [self.l @ X[:-1] - sigma]])
            step = np.linalg.solve(self._system(X), -r)
            X = X + step
            if np.linalg.norm(step) <= 1e-14 * max(1.0, np.linalg.norm(X)):
                break
        return X

    def omega_slope(self, X: np.ndarray) -> float:
        """dw/dsigma at the curve's point X: zero at a fold."""
        return float(np.linalg.solve(self._system(X), np.concatenate([np.zeros(self.hb.n), [1.0]]))[-1])


def _refine_fold(hb: HarmonicBalance, X1: np.ndarray, X2: np.ndarray) -> Fold:
    """Fold between two branch points: root of dw/dsigma on the curve R = 0, l . z = sigma, l = chord in z."""
    curve = ChordCurve(hb, X1, X2)
    sigma = brentq(lambda sg: curve.omega_slope(curve.point(sg)), curve.s1, curve.s2, xtol=1e-15,
                   rtol=4 * np.finfo(float).eps, maxiter=200)
    X = curve.point(sigma)
    return Fold(omega=float(X[-1]), amplitude=float(0.5 * np.ptp(hb.signal(X[:-1]))))



# --------------------------------------------------------------------------- free oscillation (backbone)

@dataclass(frozen=True)
class BackboneBranch:
    """Free undamped periodic orbits x(tau) = sum_k a_k cos(k tau), x(0) = peak, by harmonic balance."""

    peak: np.ndarray  # x(0), the turning point the orbit is started from [rad]
    omega: np.ndarray  # frequency of the free oscillation [rad/s]
    coefficients: np.ndarray  # (n, H + 1): a0, a1, ..., aH
    amplitude: np.ndarray  # half peak-to-peak [rad]
    first_harmonic: np.ndarray  # |a1| [rad]
    harmonics: int


def backbone_branch(joint: PendulumJoint, peaks: np.ndarray, harmonics: int = 7, n_time: int | None = None,
                    tol: float = 1e-13) -> BackboneBranch:
    """The backbone (free-response frequency against amplitude) with H harmonics, any restoring law.

    Damping and forcing of ``joint`` are ignored: the backbone is the family of free,
    undamped periodic orbits. A conservative one-degree-of-freedom orbit is symmetric in time
    about its turning points, so a cosine series is complete; starting at the turning point
    x(0) = peak removes the time-shift freedom. Unknowns a_0..a_H and w; equations: the
    cosine balance of w^2 x'' + f(x) = 0 (AFT, as in HarmonicBalance) and sum_k a_k = peak.
    The peaks are followed upward from the smallest, each solution the next one's guess
    (steps are halved where Newton fails), starting from the linear orbit at w = sqrt(f'(0)).
    """
    hb = HarmonicBalance(joint, harmonics, n_time)
    cos = np.r_[0, 2 * np.arange(1, hb.H + 1) - 1]  # columns of the cosine terms in z
    Ec, Pc = hb.E[:, cos], hb.P[cos]
    k2 = np.arange(hb.H + 1, dtype=float) ** 2
    peaks = np.asarray(peaks, dtype=float)
    if peaks.ndim != 1 or np.any(peaks <= 0) or np.any(np.diff(peaks) <= 0):
        raise ValueError("peaks must be positive and strictly increasing")
    k0 = float(tangent_stiffness(joint, np.array(0.0)))
    if k0 <= 0:
        raise ValueError(f"no small-amplitude free oscillation: f'(0) = {k0} <= 0")

    def newton(a, w, peak):
        for _ in range(60):
            x = Ec @ a
            r = np.concatenate([-(w * w) * k2 * a + Pc @ restoring(joint, x), [a.sum() - peak]])
            J = np.zeros((hb.H + 2, hb.H + 2))
            J[:-1, :-1] = -(w * w) * np.diag(k2) + Pc @ (tangent_stiffness(joint, x)[:, None] * Ec)
            J[:-1, -1] = -2.0 * w * k2 * a
            J[-1, :-1] = 1.0
            step = np.linalg.solve(J, -r)
            a, w = a + step[:-1], w + step[-1]
            if not (np.all(np.isfinite(a)) and np.isfinite(w)) or w <= 0:
                return None
            if np.linalg.norm(step) <= tol * max(1.0, np.linalg.norm(a), w):
                return a, w
        return None

    a = np.zeros(hb.H + 1)
    a[1], w, current = peaks[0] * 1e-3, np.sqrt(k0), peaks[0] * 1e-3
    coeffs, omegas = [], []
    for target in peaks:
        check_deadline(float(target), "amplitude", "rad")  # the case's time limit (runner.backends.base.time_limit)
        step = target - current
        while current < target:
            nxt = min(target, current + step)
            got = newton(a * (nxt / current), w, nxt)
            if got is None:
                step *= 0.5
                if step < 1e-9 * target:
                    raise RuntimeError(f"backbone continuation failed near peak = {current:.6g} rad")
                continue
            (a, w), current = got, nxt
        coeffs.append(a.copy())
        omegas.append(w)
    coeffs = np.array(coeffs)
    signal = coeffs @ Ec.T
    return BackboneBranch(peak=peaks, omega=np.array(omegas), coefficients=coeffs,
                          amplitude=0.5 * np.ptp(signal, axis=1), first_harmonic=np.abs(coeffs[:, 1]),
                          harmonics=hb.H)


def free_frequency(joint: PendulumJoint, peaks: np.ndarray, nodes: int = 96) -> np.ndarray:
    """Exact frequency 2 pi / T of the free undamped oscillation with turning points +-peak (energy integral).

    For an odd restoring law f (torque and gravity per unit inertia),
    T = 4 int_0^A dx / sqrt(2 (V(A) - V(x))), V' = f. With x = A sin(phi) the integrand is
    smooth on [0, pi/2]; both that integral and V(A) - V(x) = int_x^A f (no cancellation near
    the turning point) are Gauss-Legendre sums, converging exponentially for the laws here.
    Independent of harmonic balance: the reference for both backbones. Peaks at or beyond a
    softening barrier (no return) give NaN.
    """
    peaks = np.asarray(peaks, dtype=float)
    probe = np.linspace(0.0, float(np.max(peaks)), 64)
    f_pos, f_neg = restoring(joint, probe), restoring(joint, -probe)
    if not np.allclose(f_pos, -f_neg, rtol=1e-10, atol=1e-12 * max(1.0, float(np.max(np.abs(f_pos))))):
        raise ValueError("free_frequency assumes an odd restoring law (symmetric oscillation)")
    g, wq = np.polynomial.legendre.leggauss(nodes)
    phi = 0.25 * np.pi * (g + 1.0)  # nodes on [0, pi/2]
    wphi = 0.25 * np.pi * wq
    out = np.empty(peaks.shape)
    for i, amp in enumerate(peaks.flat):
        x = amp * np.sin(phi)  # (m,)
        s = x[:, None] + 0.5 * (amp - x)[:, None] * (g[None] + 1.0)  # inner nodes on [x, A]
        dv = 0.5 * (amp - x) * (restoring(joint, s) @ wq)
        with np.errstate(invalid="ignore", divide="ignore"):
            integrand = amp * np.cos(phi) / np.sqrt(2.0 * dv)
        if np.any(~(dv > 0)):
            out.flat[i] = np.nan
            continue
        out.flat[i] = TWO_PI / (4.0 * float(integrand @ wphi))
    return out
