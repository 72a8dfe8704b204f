"""Damping identification from a free-vibration record (thesis Ch. 5.1).

The thesis identified B = 22 N*mm*s/rad with MATLAB's idnlgrey from an Adams free
vibration and quotes a "94.68 % fit". Here the grey-box model is the model core's
``PendulumJoint`` (I th'' + B th' + G(th) + a th + y th^3 = 0) released from the measured
initial angle, with B and optionally a and y fitted by ``scipy.optimize.least_squares``.

Uncertainty is the usual linearised one: cov = s^2 (J^T J)^-1 with s^2 = SSR / (n - p)
and J the Jacobian of the residuals at the optimum; the 95 % intervals use Student's t.
The Jacobian is a forward difference computed in one batched solve (the model core's
systems take parameter arrays), so the base and perturbed trajectories share one step
sequence and the difference is not polluted by step-size changes of the adaptive solver.
Fit quality is the System Identification Toolbox's NRMSE fit percentage,
100 * (1 - ||y - y_hat|| / ||y - mean(y)||).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from fmu_src.model import Gravity, PendulumJoint, PolynomialTorque

from ..backends.base import check_deadline

RTOL, ATOL = 1e-11, 1e-14  # DOP853 tolerances of the model simulations
RELATIVE_STEP = 1e-6  # forward-difference step of the Jacobian, relative to each parameter


@dataclass(frozen=True)
class IdentificationResult:
    """Estimates with standard errors and 95 % confidence intervals, and the fit quality."""

    names: tuple[str, ...]
    estimate: np.ndarray
    standard_error: np.ndarray
    ci_low: np.ndarray
    ci_high: np.ndarray
    fit_percent: float  # NRMSE fit, 100 = perfect
    residual_std: float  # rad, s = sqrt(SSR / (n - p))
    simulated: np.ndarray  # rad, model response at the estimate on the measured times
    success: bool
    message: str
    covariance: np.ndarray = field(repr=False)

    def value(self, name: str) -> float:
        return float(self.estimate[self.names.index(name)])

    def interval(self, name: str) -> tuple[float, float]:
        i = self.names.index(name)
        return float(self.ci_low[i]), float(self.ci_high[i])


def nrmse_fit_percent(measured: np.ndarray, simulated: np.ndarray) -> float:
    """100 * (1 - ||y - y_hat|| / ||y - mean(y)||), as MATLAB's compare/goodnessOfFit('NRMSE')."""
    y = np.asarray(measured, dtype=float)
    return float(100.0 * (1.0 - np.linalg.norm(y - simulated) / np.linalg.norm(y - y.mean())))


def simulate_free_vibration(model: PendulumJoint, time: np.ndarray, theta0, omega0=0.0,
                            compiled: bool | None = None) -> np.ndarray:
    """theta at ``time`` (starting at time[0]); parameters may be arrays of shape (n,) for a batch.

    Returns shape (len(time),) for scalar parameters, (n, len(time)) for a batch. The right-hand side
    runs in the compiled kernels' ``lanes_rhs`` where numba and the model allow (``compiled=None``),
    else on Python floats (``compiled=False``); the two agree to rounding (the compiled one multiplies
    by 1/inertia), which moves the identified values by far less than the solver tolerance.
    """
    from scipy.integrate import solve_ivp  # ~0.4 s to import: only when a record is simulated, not when validated

    params = np.broadcast(np.asarray(model.damping), np.asarray(model.torque.a), np.asarray(model.torque.y))
    n = params.size
    y0 = np.stack([np.broadcast_to(theta0, (n,)), np.broadcast_to(omega0, (n,))]).astype(float)

    # Each lane on plain floats (fmu_src.model.elementwise): the same operations as on the (2, n) arrays, so
    # the same numbers, at ~3 us a lane and call against ~40 us of numpy overhead per call for the few lanes
    # here (1 for the residual, 1 + parameters for the Jacobian).
    from fmu_src.model import compiled as kernels

    if compiled is None:
        compiled = kernels.AVAILABLE and kernels.supports(model)
    if compiled:
        packed = kernels.pack(model, (n,) if params.ndim else ())
        table = packed.params
        inv_i = 1.0 / table[:, kernels.P_INERTIA]
        law, grav, lanes_rhs = packed.law, packed.gravity, kernels.lanes_rhs

        def rhs(t, flat):
            check_deadline(t)  # the case's time limit (runner.backends.base.time_limit)
            return lanes_rhs(law, grav, table, inv_i, t, flat)
    else:
        lanes = [_lane(model, i, params.shape) for i in range(n)]

        def rhs(t, flat):
            check_deadline(t)
            y = flat.tolist()
            out = [lane.rhs(t, [y[i], y[n + i]]) for i, lane in enumerate(lanes)]
            return [d[0] for d in out] + [d[1] for d in out]

    sol = solve_ivp(rhs, (float(time[0]), float(time[-1])), y0.reshape(-1), method="DOP853",
                    t_eval=time, rtol=RTOL, atol=ATOL)
    if not sol.success:
        raise RuntimeError(f"free-vibration simulation failed: {sol.message}")
    theta = sol.y.reshape(2, n, -1)[0]
    return theta[0] if params.ndim == 0 else theta


def _lane(model: PendulumJoint, i: int, shape: tuple[int, ...]) -> PendulumJoint:
    """Case i of a joint whose damping and torque coefficients may be arrays of ``shape``, as floats."""
    pick = lambda v: float(np.broadcast_to(v, shape).reshape(-1)[i]) if shape else float(v)  # noqa: E731
    return replace(model, damping=pick(model.damping), torque=replace(model.torque, a=pick(model.torque.a),
                                                                      y=pick(model.torque.y)))


def synthetic_record(model: PendulumJoint, time: np.ndarray, theta0: float, noise: float,
                     seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A simulated free vibration (clean) and the same with white Gaussian noise of std ``noise`` [rad].

    For tests and for the documented synthetic record under results/reference/: a known
    truth against which an identification can be judged.
    """
    clean = simulate_free_vibration(model, np.asarray(time, dtype=float), theta0)
    return clean, clean + noise * np.random.default_rng(seed).standard_normal(clean.size)


def identify_damping(time: np.ndarray, theta: np.ndarray, inertia: float, a: float, y: float = 0.0,
                     gravity: Gravity = Gravity(), fit_stiffness: bool = False, b0: float | None = None,
                     omega0: float = 0.0, fit_initial_angle: bool = True) -> IdentificationResult:
    """Fit B (and a, y when ``fit_stiffness``) of the free pendulum to a measured (time, theta).

    ``a``, ``y`` are the known joint coefficients, or the starting guess when fitted;
    ``b0`` the starting damping (default: 1 % of critical for the linearised joint).
    The model is released with velocity ``omega0`` (the thesis released from rest) from
    the initial angle "theta0", fitted from the start value theta[0] by default: taking the
    noisy first sample as exact biases B by several of its standard errors (seen in the
    Monte-Carlo test). ``fit_initial_angle=False`` uses theta[0] as measured.
    """
    from scipy.optimize import least_squares

    t = np.asarray(time, dtype=float)
    meas = np.asarray(theta, dtype=float)
    base = PendulumJoint(inertia, 0.0, PolynomialTorque(a, y), gravity)
    if b0 is None:
        b0 = 0.02 * np.sqrt(max(a + float(gravity.mgl), 1e-12) * inertia)
    names = ("B",) + (("a", "y") if fit_stiffness else ()) + (("theta0",) if fit_initial_angle else ())
    x0 = np.array([b0] + ([a, y] if fit_stiffness else []) + ([meas[0]] if fit_initial_angle else []), dtype=float)
    # Work in units of the starting values so that every parameter is O(1) to the solver.
    scale = np.where(x0 != 0, np.abs(x0), 1.0)

    def simulate(params: np.ndarray) -> np.ndarray:
        """params: shape (p,) or (p, n) in physical units."""
        model = replace(base, damping=params[0])
        if fit_stiffness:
            model = replace(model, torque=PolynomialTorque(params[1], params[2]))
        return simulate_free_vibration(model, t, params[-1] if fit_initial_angle else meas[0], omega0)

    def residual(u: np.ndarray) -> np.ndarray:
        return simulate(u * scale) - meas

    def jacobian(u: np.ndarray) -> np.ndarray:
        steps = RELATIVE_STEP * np.maximum(np.abs(u), 1e-3)
        batch = u[:, None] + np.hstack([np.zeros((u.size, 1)), np.diag(steps)])
        sims = simulate(batch * scale[:, None])
        return ((sims[1:] - sims[0]) / steps[:, None]).T

    opt = least_squares(residual, x0 / scale, jac=jacobian, method="trf", x_scale=1.0,
                        xtol=1e-12, ftol=1e-12, gtol=1e-12)
    n_obs, n_par = meas.size, x0.size
    dof = n_obs - n_par
    s2 = 2.0 * opt.cost / dof
    jac = jacobian(opt.x) / scale[None, :]  # d residual / d physical parameter
    cov = s2 * np.linalg.inv(jac.T @ jac)
    est = opt.x * scale
    se = np.sqrt(np.diag(cov))
    from scipy.stats import t as student_t  # ~0.3 s to import: only when a fit runs

    half = student_t.ppf(0.975, dof) * se
    sim = opt.fun + meas
    return IdentificationResult(names, est, se, est - half, est + half, nrmse_fit_percent(meas, sim),
                                float(np.sqrt(s2)), sim, bool(opt.success), str(opt.message), cov)


def read_angle_record(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(time [s], theta [rad]) from a CSV or Parquet file with columns ``time`` and ``theta``.

    Read by runner.reference.reference_data.read_table, the project's reader of measured data:
    CSV lines starting with ``#`` are comments (where the data come from), units may be
    given as ``time [ms]``, ``theta [deg]`` (CSV header) or field metadata (Parquet) and
    are converted; a column without a unit is taken as SI. The file is only read.
    """
    from ..reference.reference_data import read_table
    from ..units import to_si

    p = Path(path)
    frame, units = read_table(p)
    missing = {"time", "theta"} - set(frame.columns)
    if missing:
        raise ValueError(f"{p}: missing column(s) {sorted(missing)}; found {list(frame.columns)}")
    out = []
    for name, si in (("time", "s"), ("theta", "rad")):
        factor = to_si(f"1 {units[name]}", si) if units.get(name) else 1.0
        out.append(frame[name].to_numpy(dtype=float) * factor)
    return out[0], out[1]
