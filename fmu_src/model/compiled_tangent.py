"""Compiled (numba) RK4 of the forced PendulumJoint with its variational equations, batched over cases.

Why: Newton shooting, Floquet multipliers and the largest Lyapunov exponent integrate the
joint together with its tangent dynamics; on the vectorised numpy RK4 that costs ~100 numpy
calls per step whatever the batch (0.4 ms a step), so the exponent of one chaotic case took
minutes. These kernels advance each case in compiled code (in parallel over cases when
asked), in the forcing phase tau = w t of ``steady_state.integrate_periods``: RK4 steps of
h = 2 pi / steps_per_period, step i at tau0 + i h, tangent vectors stepped by RK4 alongside
the state (so they are the exact derivative of the RK4 map). Per step there is no
division and no forcing cosine: the coefficients are divided by I w once, the stage
phases' cos/sin come from a one-period table (arithmetic in ``tangent_math``, numba
kernels in ``tangent_kernels``, one per (law, gravity) pair built on first use, drivers here).
The analysis layer's Newton shooting, Floquet and Lyapunov exponents run on these wherever
they cover the joint (``runner.analysis.forced.phase_integration.use_kernels``).

Covered: what ``compiled.supports`` covers (PendulumJoint, polynomial or cable law, gravity
exact/taylor/off, Harmonic forcing, parameters arrays over cases), with its packing and its
law/gravity codes. Results agree with the numpy variational RK4 to rounding (the table and
the precomputed reciprocals round differently), not bit for bit. Without numba
(``compiled.AVAILABLE`` False, or ``numba`` None here) the same arithmetic runs over the
whole batch with numpy.

Entry points, all taking a joint and states y0 of shape (2,) or (2, *batch):
- ``monodromy``: the state after n periods (per case) and the 2x2 Jacobian of that map
  (shooting, Floquet multipliers: ``floquet_multipliers``, ``floquet_exponent``);
- ``lyapunov``: the largest exponent by Benettin's renormalisation each period, after a
  transient, with the per-period growth logs for a convergence judgement;
- ``stroboscopic``: stroboscopic points and the attractor's extent (for the period classifier).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import compiled
from .forcing import Harmonic
from .systems import PendulumJoint
from .tangent_kernels import kernel as _kernel
from .tangent_math import (
    coefficients,
    forcing_table,
    step_matrix,
    step_state,
    step_tangent,
)
from .torque import CableTorque

numba = compiled.numba
STEPS_PER_CALL = compiled.STEPS_PER_CALL  # case-steps per kernel call: bounds the time between checks
TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------- batches

@dataclass(frozen=True)
class _Batch:
    """A packed joint with its coefficient table, states (n_cases, 2) and step data."""

    law: int
    grav: int
    q: np.ndarray
    y: np.ndarray
    shape: tuple[int, ...]
    omega: np.ndarray  # (n_cases,)
    tab: np.ndarray
    h: float
    spp: int

    def out(self, a: np.ndarray) -> np.ndarray:
        """(n_cases, *rest) -> (*rest, *batch), the convention of the numpy paths (batch trailing)."""
        a = a.transpose(tuple(range(1, a.ndim)) + (0,))  # np.moveaxis(a, 0, -1) without its ~40 us of checks
        return a.reshape(a.shape[:-1] + self.shape)


def _prepare(joint: PendulumJoint, y0: np.ndarray, steps_per_period: int, tau0: float) -> _Batch:
    if int(steps_per_period) != steps_per_period or steps_per_period < 1:
        raise ValueError(f"steps_per_period must be a positive integer, got {steps_per_period!r}")
    y0 = np.asarray(y0, dtype=float)
    if y0.shape[:1] != (2,):
        raise ValueError(f"states must have shape (2,) or (2, *batch), got {y0.shape}")
    packed = compiled.pack(joint, y0.shape[1:])
    shape = packed.shape
    if np.any(packed.params[:, compiled.P_FREQ] <= 0):
        raise ValueError("a periodic steady state needs a forcing frequency > 0")
    if y0.ndim == 1:
        y0 = y0.reshape((2,) + (1,) * len(shape))
    n = packed.params.shape[0]
    y = np.broadcast_to(y0, (2,) + shape).reshape(2, n).T.copy(order="C")
    spp = int(steps_per_period)
    return _Batch(packed.law, packed.gravity, _coefficients(packed.params, packed.law), y, shape,
                  packed.params[:, compiled.P_FREQ].copy(), _forcing_table(float(tau0), spp), TWO_PI / spp, spp)


SMALL_BATCH = 64  # cases up to which a batch's coefficient table is kept for the next call with the same joint


def _coefficients(params: np.ndarray, law: int) -> np.ndarray:
    """``coefficients``, kept for small batches (by the parameter table's bytes): a sweep's Newton and jump
    iterations call the kernels thousands of times on the same few joints, and the table's ~15 numpy
    operations cost more than a short kernel call. The kernels only read it."""
    if params.shape[0] > SMALL_BATCH:
        return coefficients(params, law)
    return _kept_coefficients(np.ascontiguousarray(params, dtype=float).tobytes(), params.shape[1], law)


@functools.lru_cache(maxsize=256)
def _kept_coefficients(table: bytes, columns: int, law: int) -> np.ndarray:
    return coefficients(np.frombuffer(table).reshape(-1, columns), law)


@functools.lru_cache(maxsize=64)
def _forcing_table(tau0: float, steps_per_period: int) -> np.ndarray:
    """``forcing_table``, kept: a sweep's Newton iterations make thousands of small kernel calls with the
    same few (tau0, steps) pairs, each of which built it anew. The kernels only read it."""
    return forcing_table(tau0, steps_per_period)


def _parallel(b: _Batch, threads: int | None, periods: int | np.ndarray) -> bool:
    """Threads for a call of ``periods`` (per case, or for all) only where the work repays them."""
    if b.q.shape[0] <= 1:  # one case never runs on threads: skip the count (most Newton calls have one lane)
        return False
    steps = int(np.sum(np.broadcast_to(periods, (b.q.shape[0],)), dtype=np.int64)) * b.spp
    return compiled.parallel(threads, b.q.shape[0], steps)


def _blocks(b: _Batch, periods: int, multiple: int = 1):
    """(start, stop) period blocks of at most STEPS_PER_CALL case-steps, sizes a multiple of ``multiple``."""
    per = max(1, STEPS_PER_CALL // max(1, b.spp * b.q.shape[0]))
    per = max(multiple, per - per % multiple)
    for start in range(0, periods, per):
        yield start, min(periods, start + per)


# --------------------------------------------------------------------------- entry points

@dataclass(frozen=True)
class Stroboscopic:
    """Stroboscopic points (periods + 1, 2, *batch) at tau0 + 2 pi k (points[0] = y0), and the
    attractor's bounds low/high (2, *batch) over every step from period ``extent_from`` on."""

    points: np.ndarray
    low: np.ndarray
    high: np.ndarray

    @property
    def extent(self) -> np.ndarray:
        """max(ptp theta, ptp omega) over the tracked steps: run_forced's attractor size (NaN: escaped)."""
        return np.max(self.high - self.low, axis=0)

    @property
    def state(self) -> np.ndarray:
        return self.points[-1]


def stroboscopic(joint: PendulumJoint, y0: np.ndarray, periods: int, steps_per_period: int = 128,
                 tau0: float = 0.0, extent_from: int = 0, threads: int | None = None,
                 check: Callable[[int], None] | None = None) -> Stroboscopic:
    """The state only (no tangent), sampled once per period, with the attractor's bounds.

    The period classifier's input in one pass: a transient and a window make one call with
    ``extent_from`` = the transient's length (points over both, bounds over the window only).
    ``check(periods_done)`` runs between kernel calls (deadline, Ctrl-C).
    """
    b = _prepare(joint, y0, steps_per_period, tau0)
    n, periods = b.q.shape[0], int(periods)
    points = np.empty((n, periods + 1, 2))
    points[:, 0] = b.y
    lo, hi = np.full((n, 2), np.inf), np.full((n, 2), -np.inf)
    if numba is None:
        _numpy_strobe(b, periods, extent_from, points, lo, hi)
    else:
        kernel = _kernel("strobe", b.law, b.grav, _parallel(b, threads, periods))
        for start, stop in _blocks(b, periods):
            chunk = np.empty((n, stop - start, 2))
            kernel(b.q, b.y, b.tab, b.spp, b.h, stop - start, int(extent_from) - start, chunk, lo, hi)
            points[:, start + 1: stop + 1] = chunk
            if check is not None:
                check(stop)
    if extent_from >= periods:  # nothing tracked: the bounds of the final state
        lo, hi = points[:, -1].copy(), points[:, -1].copy()
    return Stroboscopic(b.out(points), b.out(lo), b.out(hi))


@dataclass(frozen=True)
class TangentLyapunov:
    """Largest Lyapunov exponent [1/s] per case with its record (batch shape trailing).

    ``logs[r]`` is the sum of ln(growth) over record block r (``record_every`` periods);
    ``running[r]`` the estimate after that block: cumsum(logs)[r] / elapsed time.
    """

    exponent: np.ndarray
    running: np.ndarray
    logs: np.ndarray
    state: np.ndarray  # (2, *batch) at the end
    tangent: np.ndarray  # (2, *batch) unit tangent vector at the end
    record_every: int


def lyapunov(joint: PendulumJoint, y0: np.ndarray, periods: int, steps_per_period: int = 128,
             transient_periods: int = 0, tau0: float = 0.0, tangent0: np.ndarray | None = None,
             record_every: int = 1, threads: int | None = None,
             check: Callable[[int], None] | None = None) -> TangentLyapunov:
    """Benettin's estimate: after ``transient_periods`` of the state alone, the state and one tangent
    vector (default (1, 0), normalised) for ``periods`` periods, renormalised after each.
    ``check(periods_done)`` runs between kernel calls, of the transient and then of the run.

    With record_every = 1 ``running`` is the numpy ``largest_lyapunov``'s running estimate,
    from which its convergence judgement follows; a larger value bounds the record's size for
    big batches (periods must be a multiple of it).
    """
    if periods < 1 or periods % record_every:
        raise ValueError("periods must be >= 1 and a multiple of record_every")
    if transient_periods:
        y0 = stroboscopic(joint, y0, transient_periods, steps_per_period, tau0, extent_from=transient_periods,
                          threads=threads, check=check).state
    b = _prepare(joint, y0, steps_per_period, tau0)
    n = b.q.shape[0]
    t0 = np.array([1.0, 0.0]) if tangent0 is None else np.asarray(tangent0, dtype=float)
    if t0.ndim == 1:
        t0 = t0.reshape((2,) + (1,) * len(b.shape))
    tv = np.broadcast_to(t0, (2,) + b.shape).reshape(2, n).T.copy(order="C")
    tv /= np.linalg.norm(tv, axis=1, keepdims=True)
    records = np.empty((n, periods // record_every))
    if numba is None:
        logs = _numpy_lyapunov(b, tv, periods)
        records[:] = logs.reshape(n, -1, record_every).sum(axis=2)
    else:
        kernel = _kernel("lyapunov", b.law, b.grav, _parallel(b, threads, periods))
        for start, stop in _blocks(b, periods, record_every):
            logs = np.empty((n, stop - start))
            kernel(b.q, b.y, tv, b.tab, b.spp, b.h, stop - start, logs)
            records[:, start // record_every: stop // record_every] = logs.reshape(n, -1, record_every).sum(axis=2)
            if check is not None:
                check(stop)
    elapsed = np.arange(1, records.shape[1] + 1) * record_every * (TWO_PI / b.omega)[:, None]
    running = np.cumsum(records, axis=1) / elapsed
    return TangentLyapunov(b.out(running[:, -1]), b.out(running), b.out(records), b.out(b.y), b.out(tv),
                           int(record_every))


@dataclass(frozen=True)
class Monodromy:
    """state (2, *batch) after the periods; matrix (2, 2, *batch): matrix[r, c] = d state_r / d y0_c."""

    state: np.ndarray
    matrix: np.ndarray

    @property
    def multipliers(self) -> np.ndarray:
        return floquet_multipliers(self.matrix)


def monodromy(joint: PendulumJoint, y0: np.ndarray, periods: int | np.ndarray = 1, steps_per_period: int = 128,
              tau0: float = 0.0, threads: int | None = None) -> Monodromy:
    """The RK4 map over ``periods`` forcing periods (an integer per case allowed) and its exact Jacobian.

    For shooting: Newton on P -> Phi(P) - P uses state - y0 and matrix - I. For a periodic
    orbit of p periods, ``periods`` = p gives its Floquet multipliers.
    """
    b = _prepare(joint, y0, steps_per_period, tau0)
    n = b.q.shape[0]
    nper = np.broadcast_to(np.asarray(periods, dtype=np.int64), b.shape).reshape(n).copy()
    if np.any(nper < 0):
        raise ValueError("periods must be >= 0")
    mats = np.empty((n, 2, 2))
    if numba is None:
        _numpy_monodromy(b, nper, mats)
    else:
        _kernel("monodromy", b.law, b.grav, _parallel(b, threads, nper))(b.q, b.y, nper, b.tab, b.spp, b.h, mats)
    return Monodromy(b.out(b.y), b.out(mats))


def monodromy_map(joint: PendulumJoint, lanes: tuple[int, ...], steps_per_period: int = 128,
                  tau0: float = 0.0) -> Callable[[np.ndarray], Monodromy]:
    """``y0 -> monodromy(joint, y0, 1, steps_per_period, tau0)`` for states of shape (2, *lanes), with the
    joint packed once: Newton shooting calls the one-period map several times per orbit on the same joint,
    and packing it (parameter table, coefficient and forcing tables, thread rule) cost about as much as
    the one-lane kernel call. Same kernel, same arguments, so the same numbers as ``monodromy``."""
    b = _prepare(joint, np.zeros((2,) + tuple(lanes)), steps_per_period, tau0)
    n = b.q.shape[0]
    nper = np.ones(n, dtype=np.int64)
    run = None if numba is None else _kernel("monodromy", b.law, b.grav, _parallel(b, None, nper))
    full = (2,) + b.shape

    def advance(y0: np.ndarray) -> Monodromy:
        y0 = np.asarray(y0, dtype=float)
        if y0.ndim == 1:
            y0 = y0.reshape((2,) + (1,) * len(b.shape))
        batch = _Batch(b.law, b.grav, b.q, np.broadcast_to(y0, full).reshape(2, n).T.copy(order="C"), b.shape,
                       b.omega, b.tab, b.h, b.spp)
        mats = np.empty((n, 2, 2))
        if run is None:
            _numpy_monodromy(batch, nper, mats)
        else:
            run(batch.q, batch.y, nper, batch.tab, batch.spp, batch.h, mats)
        return Monodromy(batch.out(batch.y), batch.out(mats))

    return advance


def floquet_multipliers(matrix: np.ndarray) -> np.ndarray:
    """Eigenvalues (2, *batch) of 2x2 matrices (2, 2, *batch) in closed form (trace, determinant)."""
    m = np.asarray(matrix, dtype=float)
    tr, det = m[0, 0] + m[1, 1], m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0]
    disc = np.sqrt((0.25 * tr * tr - det).astype(complex))
    return np.stack([0.5 * tr + disc, 0.5 * tr - disc])


def floquet_exponent(joint: PendulumJoint, mono: Monodromy, periods: int | np.ndarray) -> np.ndarray:
    """ln max |multiplier| / (p T) [1/s]: the largest Lyapunov exponent of a p-periodic orbit."""
    omega = np.asarray(joint.forcing.frequency, dtype=float)
    with np.errstate(divide="ignore"):
        return np.log(np.max(np.abs(mono.multipliers), axis=0)) / (np.asarray(periods) * TWO_PI / omega)


# --------------------------------------------------------------------------- without numba

def _numpy_strobe(b: _Batch, periods: int, extent_from: int, points, lo, hi) -> None:
    qt, th, om = b.q.T, b.y[:, 0].copy(), b.y[:, 1].copy()
    for k in range(periods):
        if k == extent_from:
            lo[:] = np.minimum(lo, np.stack([th, om], axis=1))
            hi[:] = np.maximum(hi, np.stack([th, om], axis=1))
        for i in range(b.spp):
            th, om = step_state(b.law, b.grav, qt, th, om, b.h, b.tab, 2 * i)
            if k >= extent_from:
                lo[:] = np.minimum(lo, np.stack([th, om], axis=1))
                hi[:] = np.maximum(hi, np.stack([th, om], axis=1))
        points[:, k + 1, 0], points[:, k + 1, 1] = th, om
    b.y[:, 0], b.y[:, 1] = th, om


def _numpy_lyapunov(b: _Batch, tv: np.ndarray, periods: int) -> np.ndarray:
    qt, th, om, v, u = b.q.T, b.y[:, 0].copy(), b.y[:, 1].copy(), tv[:, 0].copy(), tv[:, 1].copy()
    logs = np.empty((b.q.shape[0], periods))
    for k in range(periods):
        for i in range(b.spp):
            th, om, v, u = step_tangent(b.law, b.grav, qt, th, om, v, u, b.h, b.tab, 2 * i)
        norm = np.sqrt(v * v + u * u)
        logs[:, k] = np.log(norm)
        v, u = v / norm, u / norm
    b.y[:, 0], b.y[:, 1], tv[:, 0], tv[:, 1] = th, om, v, u
    return logs


def _numpy_monodromy(b: _Batch, nper: np.ndarray, mats: np.ndarray) -> None:
    qt, n = b.q.T, b.q.shape[0]
    z = (b.y[:, 0].copy(), b.y[:, 1].copy(), np.ones(n), np.zeros(n), np.zeros(n), np.ones(n))
    for k in range(int(nper.max(initial=0))):
        new = z
        for i in range(b.spp):
            new = step_matrix(b.law, b.grav, qt, *new, b.h, b.tab, 2 * i)
        z = tuple(np.where(nper > k, a, old) for a, old in zip(new, z))  # a lane stops after its periods
    b.y[:, 0], b.y[:, 1] = z[0], z[1]
    mats[:, 0, 0], mats[:, 1, 0], mats[:, 0, 1], mats[:, 1, 1] = z[2], z[3], z[4], z[5]


def warm_up(threads: int | None = None) -> None:
    """Compile (or load from the disk cache) the serial kernels of both laws, default gravity, now."""
    for torque in (None, CableTorque(3, 500.0, 20.0)):
        kw = {} if torque is None else {"torque": torque}
        joint = PendulumJoint(inertia=np.ones(2), forcing=Harmonic(1.0, 1.0), **kw)
        monodromy(joint, np.zeros(2), 1, 4, threads=threads)
        lyapunov(joint, np.zeros(2), 1, 4, threads=threads)
        stroboscopic(joint, np.zeros(2), 1, 4, threads=threads)

