"""scipy's Radau IIA (order 5) with its per-step Python overhead removed, the same arithmetic.

Why: a stiff two-inertia SEA case (ch6_3_two_inertia_si) takes ~5,000 Radau steps, each with 2-6
Newton iterations; scipy spends most of a step outside the right-hand side and LAPACK: the
wrappers around ``fun`` (call counting, ``np.asarray``), ``lu_factor``/``lu_solve`` argument handling
(~60-100 us each: batch dispatch, array-API checks, ``asarray_chkfinite``), ``np.linalg.norm``'s
dispatch, and the dense output's ``__call__`` checks for the Newton start guess. ``LeanRadau`` is
scipy 1.17's ``Radau._step_impl`` and ``solve_collocation_system`` with those calls replaced by the
operations they end in: ``dgetrf``/``zgetrf`` and ``dgetrs``/``zgetrs`` on the same arrays, the RMS
norm as ``sqrt(x.dot(x)) / sqrt(n)`` (what ``np.linalg.norm`` computes for a real array), the dense
output's ``_call_impl``. Every floating-point operation is the one scipy does, in the same order, so
the steps, the states and the dense output are bitwise scipy's (tests/test_lean_radau.py checks
that against ``scipy.integrate.Radau`` itself). Only dense Jacobians (estimated by ``num_jac``,
or given) are covered; sparse ones fall back to scipy's code.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import Radau
from scipy.integrate._ivp import radau as _r
from scipy.linalg.lapack import dgetrf, dgetrs, zgetrf, zgetrs

_C, _E, _T, _TI = _r.C, _r.E, _r.T, _r.TI
_TI_REAL, _TI_COMPLEX = _r.TI_REAL, _r.TI_COMPLEX
_MU_REAL, _MU_COMPLEX = _r.MU_REAL, _r.MU_COMPLEX
_MAXITER = _r.NEWTON_MAXITER
_SAFETY_ITER = 0.9 * (2 * _MAXITER + 1)


def _rms(x: np.ndarray) -> float:
    """scipy's ``common.norm``: ``np.linalg.norm(x) / x.size ** 0.5``, i.e. sqrt of the raveled dot."""
    flat = x.ravel(order="K")
    return math.sqrt(flat.dot(flat)) / x.size ** 0.5


def _factor(getrf, a: np.ndarray):
    """``lu_factor(a, overwrite_a=True)`` of a finite square matrix: LAPACK getrf on it (a warning on a
    singular matrix, as lu_factor gives)."""
    if not np.isfinite(a).all():
        raise ValueError("array must not contain infs or NaNs")
    lu, piv, info = getrf(a, overwrite_a=True)
    if info < 0:
        raise ValueError(f"illegal value in {-info}th argument of internal getrf (lu_factor)")
    if info > 0:
        import warnings

        from scipy.linalg import LinAlgWarning

        warnings.warn(f"Diagonal number {info} is exactly zero. Singular matrix.", LinAlgWarning, stacklevel=3)
    return lu, piv


def _solve(getrs, lu_piv, b: np.ndarray) -> np.ndarray:
    """``lu_solve(lu_piv, b, overwrite_b=True)``: LAPACK getrs (lu_solve's finite check kept)."""
    if not np.isfinite(b).all():
        raise ValueError("array must not contain infs or NaNs")
    x, info = getrs(lu_piv[0], lu_piv[1], b, overwrite_b=True)
    if info != 0:
        raise ValueError(f"illegal value in {-info}th argument of internal getrs")
    return x


class _DenseOutput(_r.RadauDenseOutput):
    """scipy's Radau dense output; the powers of x as two products where scipy tiles x and takes
    ``cumprod`` (which multiplies the same numbers in the same order)."""

    def _call_impl(self, t):
        x = (t - self.t_old) / self.h
        if self.order != 2 or t.ndim != 1:
            return super()._call_impl(t)
        p = np.empty((3, x.shape[0]))
        p[0] = x
        np.multiply(x, x, out=p[1])
        np.multiply(p[1], x, out=p[2])
        y = np.dot(self.Q, p)  # not multiplied by h, as in scipy
        y += self.y_old[:, None]
        return y


class LeanRadau(Radau):
    """scipy's Radau; ``plain_fun(t, y)`` (optional) is the right-hand side without scipy's wrappers
    (it must return what the wrapped one does: a float array of the state's shape)."""

    def __init__(self, fun, t0, y0, t_bound, plain_fun=None, **kwargs):
        super().__init__(fun, t0, y0, t_bound, **kwargs)
        self._plain = plain_fun
        self._lean = isinstance(self.J, np.ndarray) and self.J.dtype == float

    def _rhs(self, t, y):
        if self._plain is None:
            return self.fun(t, y)
        self.nfev += 1
        return self._plain(t, y)

    def _collocation(self, t, y, h, Z0, scale, LU_real, LU_complex):
        """scipy's ``solve_collocation_system`` with the direct calls (see the module docstring)."""
        n = y.shape[0]
        M_real = _MU_REAL / h
        M_complex = _MU_COMPLEX / h
        W = _TI.dot(Z0)
        Z = Z0
        F = np.empty((3, n))
        ch = h * _C
        dW_norm_old = None
        dW = np.empty_like(W)
        converged = False
        rate = None
        for k in range(_MAXITER):
            for i in range(3):
                F[i] = self._rhs(t + ch[i], y + Z[i])
            if not np.isfinite(F).all():
                break
            f_real = F.T.dot(_TI_REAL) - M_real * W[0]
            f_complex = F.T.dot(_TI_COMPLEX) - M_complex * (W[1] + 1j * W[2])
            dW_real = _solve(dgetrs, LU_real, f_real)
            dW_complex = _solve(zgetrs, LU_complex, f_complex)
            dW[0] = dW_real
            dW[1] = dW_complex.real
            dW[2] = dW_complex.imag
            dW_norm = _rms(dW / scale)
            if dW_norm_old is not None:
                rate = dW_norm / dW_norm_old
            if rate is not None and (rate >= 1 or rate ** (_MAXITER - k) / (1 - rate) * dW_norm > self.newton_tol):
                break
            W += dW
            Z = _T.dot(W)
            if dW_norm == 0 or rate is not None and rate / (1 - rate) * dW_norm < self.newton_tol:
                converged = True
                break
            dW_norm_old = dW_norm
        return converged, k + 1, Z, rate

    def _step_impl(self):  # scipy 1.17 Radau._step_impl, dense-Jacobian branch, lean calls
        if not self._lean:
            return super()._step_impl()
        t = self.t
        y = self.y
        f = self.f
        max_step = self.max_step
        atol = self.atol
        rtol = self.rtol

        min_step = 10 * np.abs(np.nextafter(t, self.direction * np.inf) - t)
        if self.h_abs > max_step:
            h_abs = max_step
            h_abs_old = None
            error_norm_old = None
        elif self.h_abs < min_step:
            h_abs = min_step
            h_abs_old = None
            error_norm_old = None
        else:
            h_abs = self.h_abs
            h_abs_old = self.h_abs_old
            error_norm_old = self.error_norm_old

        J = self.J
        LU_real = self.LU_real
        LU_complex = self.LU_complex
        current_jac = self.current_jac
        jac = self.jac
        I = self.I

        rejected = False
        step_accepted = False
        message = None
        while not step_accepted:
            if h_abs < min_step:
                return False, self.TOO_SMALL_STEP
            h = h_abs * self.direction
            t_new = t + h
            if self.direction * (t_new - self.t_bound) > 0:
                t_new = self.t_bound
            h = t_new - t
            h_abs = np.abs(h)

            if self.sol is None:
                Z0 = np.zeros((3, y.shape[0]))
            else:
                Z0 = self.sol._call_impl(t + h * _C).T - y
            scale = atol + np.abs(y) * rtol

            converged = False
            while not converged:
                if LU_real is None or LU_complex is None:
                    self.nlu += 2
                    LU_real = _factor(dgetrf, _MU_REAL / h * I - J)
                    LU_complex = _factor(zgetrf, _MU_COMPLEX / h * I - J)
                converged, n_iter, Z, rate = self._collocation(t, y, h, Z0, scale, LU_real, LU_complex)
                if not converged:
                    if current_jac:
                        break
                    J = self.jac(t, y, f)
                    current_jac = True
                    LU_real = None
                    LU_complex = None

            if not converged:
                h_abs *= 0.5
                LU_real = None
                LU_complex = None
                continue

            y_new = y + Z[-1]
            ZE = Z.T.dot(_E) / h
            error = _solve(dgetrs, LU_real, f + ZE)
            scale = atol + np.maximum(np.abs(y), np.abs(y_new)) * rtol
            error_norm = _rms(error / scale)
            safety = _SAFETY_ITER / (2 * _MAXITER + n_iter)

            if rejected and error_norm > 1:
                error = _solve(dgetrs, LU_real, self._rhs(t, y + error) + ZE)
                error_norm = _rms(error / scale)

            if error_norm > 1:
                factor = _r.predict_factor(h_abs, h_abs_old, error_norm, error_norm_old)
                h_abs *= max(_r.MIN_FACTOR, safety * factor)
                LU_real = None
                LU_complex = None
                rejected = True
            else:
                step_accepted = True

        recompute_jac = jac is not None and n_iter > 2 and rate > 1e-3
        factor = _r.predict_factor(h_abs, h_abs_old, error_norm, error_norm_old)
        factor = min(_r.MAX_FACTOR, safety * factor)
        if not recompute_jac and factor < 1.2:
            factor = 1
        else:
            LU_real = None
            LU_complex = None

        f_new = self._rhs(t_new, y_new)
        if recompute_jac:
            J = jac(t_new, y_new, f_new)
            current_jac = True
        elif jac is not None:
            current_jac = False

        self.h_abs_old = self.h_abs
        self.error_norm_old = error_norm
        self.h_abs = h_abs * factor
        self.y_old = y
        self.t = t_new
        self.y = y_new
        self.f = f_new
        self.Z = Z
        self.LU_real = LU_real
        self.LU_complex = LU_complex
        self.current_jac = current_jac
        self.J = J
        self.t_old = t
        self.sol = _DenseOutput(t, t_new, y, np.dot(Z.T, _r.P))
        return step_accepted, message
