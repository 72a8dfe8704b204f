"""The native backend: scipy's adaptive solvers (DOP853 as reference) or fixed-step RK4."""

from __future__ import annotations

from bisect import bisect_right

import numpy as np

from fmu_src.model import System, rk4_grid, stack

from .base import (DivergenceError, check_deadline, SolverOptions, TimeGrid, Trajectory, check_finite,
                   register_backend, trajectory_from_states)

_SCIPY_METHODS = {"dop853": "DOP853", "rk45": "RK45", "radau": "Radau", "lsoda": "LSODA"}


def integrate_states(system: System, initial: np.ndarray, t: np.ndarray,
                     options: SolverOptions) -> np.ndarray:
    """States of shape (n_state, len(t)) on the grid t; RK4 also accepts batched initial states."""
    y0 = np.asarray(initial, dtype=float)
    if options.method == "rk4":
        step = options.step if options.step is not None else float(t[1] - t[0]) / 10.0
        states = rk4_grid(system.rhs, t, y0, step,
                          check=lambda tk, y: check_finite(tk, y, options.theta_bound))
        return np.moveaxis(states, 0, 1)
    return solve_on_grid(system.rhs, t, y0, options, on_floats=system.float_rhs())


def float_rhs(rhs):
    """``rhs`` called with the state as a list of floats: the model's functions then stay on plain floats
    (fmu_src.model.elementwise), ~10x cheaper per call than on numpy scalars, the same numbers."""
    return lambda t, y: rhs(t, y.tolist())


def solve_on_grid(rhs, t: np.ndarray, y0: np.ndarray, options: SolverOptions, on_floats=None) -> np.ndarray:
    """States (n_state, len(t)) from scipy's adaptive solver ``options.method``: the loop of ``solve_ivp``
    (the solver's steps, its dense output at the points of ``t`` each step passed) with the escape test
    |theta| >= theta_bound as plain comparisons after each step instead of an event (solve_ivp's event
    machinery cost ~25 us a step, a fifth of a long LSODA case). The same steps, the same samples, the
    same escape time (the root of the dense output, found as solve_ivp finds an event's).

    The solver calls the right-hand side without scipy's two wrappers (call counting, ``np.asarray``
    of what already is a float array), Radau is ``LeanRadau`` (scipy's steps without its per-call
    argument handling) and the dense output is evaluated by its ``_call_impl`` (``__call__`` only checks
    the argument's shape): the same arithmetic, so the same numbers (tests/test_lean_radau.py).
    ``on_floats`` (``System.float_rhs()``) is ``rhs`` for a list of floats with the model's parameters read
    once: it is what the solver's steps call, where given (the same numbers, tests/test_model_floats.py)."""
    from scipy.integrate import DOP853, LSODA, RK45  # ~0.5 s to import: not for RK4, nor for reused cases
    from scipy.optimize import brentq

    bound = options.theta_bound
    wrapped = float_rhs(rhs)

    if on_floats is not None:
        def plain(tk, y):
            return on_floats(tk, y.tolist())  # the model's state(): a float array
    else:
        def plain(tk, y):
            return np.asarray(rhs(tk, y.tolist()), dtype=float)

    if options.method == "radau":
        from .lean_radau import LeanRadau

        solver = LeanRadau(wrapped, float(t[0]), y0, float(t[-1]), plain_fun=plain,
                           rtol=options.rtol, atol=options.atol)
    else:
        solver_class = {"dop853": DOP853, "rk45": RK45, "lsoda": LSODA}[options.method]
        solver = solver_class(wrapped, float(t[0]), y0, float(t[-1]), rtol=options.rtol, atol=options.atol)
        if options.method == "lsoda":
            solver._lsoda_solver.f = plain  # ode.f: what the Fortran loop calls back
        else:
            solver.fun = plain  # what rk_step and the dense output's extra stages call
    check_deadline(float(t[0]))
    grid = t.tolist()
    inside = bound - abs(y0[0])  # solve_ivp's event value g = bound - |theta|: escape where its sign changes
    pieces, done = [], 0
    while True:
        message = solver.step()
        if solver.status == "failed":
            raise RuntimeError(f"{options.method} failed: {message}")
        now, y = solver.t, solver.y
        check_deadline(now)
        g = bound - abs(y[0])
        if (inside <= 0 <= g) or (inside >= 0 >= g):
            sol = solver.dense_output()
            eps = 4 * np.finfo(float).eps
            t_esc = brentq(lambda s: bound - abs(sol(s)[0]), solver.t_old, now, xtol=eps, rtol=eps)
            raise DivergenceError(f"|theta| exceeded the bound {bound:g} rad at t = {t_esc:.6g} s")
        inside = g
        upto = bisect_right(grid, now)  # np.searchsorted(t, now, side="right") on the list
        if upto > done:
            pieces.append(solver.dense_output()._call_impl(t[done:upto]))
            done = upto
        if solver.status == "finished":
            break
    states = np.hstack(pieces)
    if not np.all(np.isfinite(states)):
        raise DivergenceError("state became non-finite")
    return states


@register_backend("native")
class NativeBackend:
    """Integrates the model core's equations directly in this process."""

    name = "native"

    def simulate(self, system: System, initial: np.ndarray, grid: TimeGrid,
                 options: SolverOptions) -> Trajectory:
        """One case. Fixed-step RK4 that the compiled kernels cover and that is long enough to repay
        their load (``use_compiled``) runs as a batch of one: a long run costs milliseconds, not the
        numpy loop's ~0.1 ms per step. A short case alone takes numpy where its batch might take the
        kernels; the two agree to rounding (unforced joints: ~1e-15, well inside cjoint diff's tolerance)."""
        t = grid.points()
        if options.method == "rk4" and use_compiled([system], rk4_steps(t, options.rk4_step(grid))):
            result = simulate_batch([system], [initial], grid, options, compiled=True)[0]
            if isinstance(result, Exception):
                raise result
            return result
        return trajectory_from_states(system, t, integrate_states(system, initial, t, options))


# Cost model of the choice (numpy RK4 of PendulumJoint measured on this 2-core machine): the vectorised numpy
# RK4 pays a fixed Python overhead per step plus a little per case in the batch; the compiled kernels cost
# numba's import and their load from the disk cache once per process (~2 s; a worker forked from the
# runner's forkserver has numba imported already), then ~0.1 us a case-step. So what decides is the numpy
# time of the whole batch, steps x (overhead + cases x per case), not the steps per case: 2,000 steps are
# ~0.2 s of numpy alone but ~8 s in a batch of 10,000 cases. The bar is the numpy time of one 10,000-step
# case (~1 s), the earlier per-case threshold, between a one-off run (load ~2 s) and a worker's many batches.
NUMPY_STEP_S = 1.0e-4  # numpy RK4 overhead per step, whatever the batch
NUMPY_CASE_STEP_S = 4.0e-7  # and per case in it
COMPILED_MIN_NUMPY_S = 1.0  # compiled when the numpy path would take at least this long


def rk4_steps(t: np.ndarray, step: float) -> int:
    """Number of fixed RK4 steps over the grid ``t``: what ``use_compiled`` decides by."""
    return int(np.ceil((t[-1] - t[0]) / step))


def numpy_seconds(n_steps: int, n_cases: int) -> float:
    """Estimated seconds of the numpy RK4 for a batch of ``n_cases`` over ``n_steps`` (cost model above)."""
    return n_steps * (NUMPY_STEP_S + NUMPY_CASE_STEP_S * n_cases)


def use_compiled(systems: list[System], n_steps: int) -> bool:
    """Whether the compiled kernels (fmu_src.model.compiled) run this batch: numba installed, every
    system one they reproduce, and the batch's numpy time (``numpy_seconds``: steps and cases
    together, not steps per case) at least COMPILED_MIN_NUMPY_S. Decided by the batch alone, not by
    what this process loaded before; the two paths agree to rounding (tests/test_compiled.py)."""
    import importlib.util

    if numpy_seconds(n_steps, len(systems)) < COMPILED_MIN_NUMPY_S or importlib.util.find_spec("numba") is None:
        return False
    from fmu_src.model import compiled

    return compiled.AVAILABLE and all(compiled.supports(s) for s in systems)


def simulate_batch(systems: list[System], initials: list[np.ndarray], grid: TimeGrid,
                   options: SolverOptions, compiled: bool | None = None) -> list[Trajectory | Exception]:
    """Fixed-step RK4 for many cases at once: the systems are stacked into one with array
    parameters and advanced together. A case that diverges does not stop the others: its
    column turns non-finite or leaves the bound and is reported as a DivergenceError.

    ``compiled`` picks the numba kernels (True) or the vectorised numpy path (False); None
    decides by ``use_compiled``. Both give the same numbers to rounding (tests/test_compiled.py).
    """
    if options.method != "rk4":
        raise ValueError("batched integration is fixed-step RK4 only")
    t = grid.points()
    batch = stack(systems)
    y0 = np.stack([np.asarray(y, dtype=float) for y in initials], axis=-1)
    step = options.rk4_step(grid)
    if compiled is None:
        compiled = use_compiled(systems, rk4_steps(t, step))
    with np.errstate(all="ignore"):  # diverging columns overflow; judged per case below
        if compiled:
            from fmu_src.model.compiled import rk4_grid_batch

            states = rk4_grid_batch(batch, t, y0, step, theta_bound=options.theta_bound, check=check_deadline)
        else:
            states = rk4_grid(batch.rhs, t, y0, step, check=lambda tk, y: check_deadline(tk))
    out: list[Trajectory | Exception] = []
    for i, system in enumerate(systems):
        y = states[:, :, i].T  # (n_state, n_time)
        bad = ~np.isfinite(y).all(axis=0) | (np.abs(y[0]) > options.theta_bound)
        if bad.any():
            k = int(np.argmax(bad))
            reason = "state became non-finite" if not np.isfinite(y[:, k]).all() else f"|theta| exceeded the bound {options.theta_bound:g} rad"
            out.append(DivergenceError(f"{reason} at t = {t[k]:.6g} s"))
        else:
            out.append(trajectory_from_states(system, t, y))
    return out
