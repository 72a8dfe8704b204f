"""Compiled (numba) RK4 for the forced PendulumJoint, batched over cases.

Why: the vectorised numpy RK4 pays ~40 numpy calls of Python overhead per step whatever
the batch size, so a sweep of a few hundred cases runs an order of magnitude slower
than a compiled loop. These kernels advance each case in compiled code (in parallel
over cases when asked) with the arithmetic of ``rk4_step`` on ``PendulumJoint.rhs``: the
same step times and operation order, so results agree with the numpy path to rounding
(x*x*x here where numpy calls pow; the cable Jacobian analytic here, complex-step there:
both exact to ~1e-15).

Covered: ``PendulumJoint`` with ``PolynomialTorque`` or ``CableTorque``, gravity
exact/taylor/off, ``Harmonic`` forcing; parameters may be arrays over cases. Anything
else (``supports`` says so) stays on the numpy path. numba is optional: without it
``AVAILABLE`` is False and both entry points run the same scheme with numpy (slowly). Kernels are compiled on first use
and cached on disk (``cache=True``); ``warm_up()`` pays that cost explicitly.

Two entry points:
- ``rk4_grid_batch``: states on an output grid, the fixed-step scheme of ``rk4_grid``
  (used by the native backend's ``simulate_batch``);
- ``rk4_forced_periods``: whole forcing periods in the forcing phase tau = w t, the scheme
  of ``runner.analysis.forced.phase_integration.integrate_periods`` (state carried by the caller).
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import multiprocessing
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterator

import numpy as np

from .forcing import Harmonic
from .stepping import rk4_grid, rk4_step
from .systems import PendulumJoint
from .torque import CableTorque, PolynomialTorque, cable_length_and_slope

try:  # optional dependency: without it the entry points below use the numpy path
    import numba
    AVAILABLE = True
except ImportError:  # pragma: no cover - exercised only where numba is absent
    numba = None
    AVAILABLE = False

LAW_POLYNOMIAL, LAW_CABLE = 0, 1
GRAVITY_CODES = {"off": 0, "exact": 1, "taylor": 2}
# Columns of the per-case parameter table.
P_INERTIA, P_DAMPING, P_AMP, P_FREQ, P_PHASE, P_OFFSET, P_MGL = range(7)
P_LAW = 7  # polynomial: a, y; cable: N, k, F0, l3, lam, lam1, l(0)
N_PARAMS = 14
STEPS_PER_CALL = 4_000_000  # case-steps per kernel call: bounds the time between deadline checks


def _jit(**kwargs):
    if numba is None:
        return lambda f: f
    return numba.njit(cache=True, nogil=True, error_model="numpy", **kwargs)


def jit_pair(kernel: Callable, law: int, grav: int, parallel: bool) -> Callable:
    """Compile a closure over one (law, gravity) pair as its own cached function.

    numba names a function's cache files after its qualified name: renamed per pair, each pair has
    its own index file, so two processes compiling different pairs at once cannot both claim one
    data file of a shared index (which holds the same signature for every pair of a closure).
    The first compile of the pair in a process waits for any other process compiling it
    (``CompiledOnce``).
    """
    kernel.__qualname__ = f"{kernel.__qualname__}_law{law}_grav{grav}_{'parallel' if parallel else 'serial'}"
    dispatcher = _jit(parallel=parallel)(kernel)
    return dispatcher if numba is None else CompiledOnce(dispatcher)


@contextlib.contextmanager
def compile_lock(dispatcher) -> Iterator[None]:
    """Hold an exclusive file lock named after ``dispatcher``'s function (and its source file) while its
    first signature compiles or loads. Without it, the pool's workers, starting a study's chunks at the
    same moment on an empty cache, each compiled the same kernel (on the 2-core machine: ~10 s of CPU
    twice over in the main job); with it, the others wait and then load what the first wrote to the
    disk cache. Where locks are not available (no fcntl, a folder that cannot be written), no lock."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows
        yield
        return
    func = dispatcher.py_func
    where = hashlib.sha1(func.__code__.co_filename.encode()).hexdigest()[:12]
    folder = Path(numba.config.CACHE_DIR or tempfile.gettempdir()) / f"cjoint-compile-locks-{os.getuid()}"
    try:
        folder.mkdir(parents=True, exist_ok=True)
        handle = open(folder / f"{func.__module__}.{func.__qualname__}-{where}.lock", "a")
    except OSError:
        yield
        return
    with handle:
        fcntl.flock(handle, fcntl.LOCK_EX)  # released on close, or by the system if this process dies
        yield


class CompiledOnce:
    """A numba dispatcher whose first call in a process compiles (or loads from the disk cache) under
    ``compile_lock``; every later call goes straight to the dispatcher. Each entry kernel is called with
    one signature, so once it has one, nothing more is compiled."""

    __slots__ = ("dispatcher",)

    def __init__(self, dispatcher) -> None:
        self.dispatcher = dispatcher

    def __call__(self, *args):
        if not self.dispatcher.overloads:
            with compile_lock(self.dispatcher):
                self.dispatcher.compile(tuple(numba.typeof(a) for a in args))
        return self.dispatcher(*args)


prange = numba.prange if numba is not None else range
# A case index as int64 in both loops: numba's parallel loop hands its body an unsigned index, so without
# the cast a threaded kernel compiled its whole case function (the RK4 and the model inlined) a second
# time for uint64, next to the int64 one of the first typing pass and of the serial kernel (+2-4 s cold).
index = np.int64


# --------------------------------------------------------------------------- packing

@dataclass(frozen=True)
class PackedJoint:
    """A batch of PendulumJoints as plain numbers: law and gravity codes, params (n_cases, N_PARAMS)."""

    law: int
    gravity: int
    params: np.ndarray
    shape: tuple[int, ...]  # batch shape the flat cases came from


def supports(system: object) -> bool:
    """True when the compiled kernels reproduce ``system.rhs`` exactly."""
    return (type(system) is PendulumJoint and type(system.forcing) is Harmonic
            and type(system.torque) in (PolynomialTorque, CableTorque))


def pack(joint: PendulumJoint, extra_shape: tuple[int, ...] = ()) -> PackedJoint:
    """Flatten a (possibly array-valued) joint into the kernels' parameter table; the batch shape is
    that of its parameters broadcast with ``extra_shape`` (e.g. the initial states' batch).

    Derived numbers (m g l, the cable rest length) are computed by the model objects
    themselves so that they are the very values the numpy path uses.
    """
    if not supports(joint):
        raise TypeError(f"no compiled kernel for {type(joint).__name__} with {type(joint.torque).__name__}")
    law = joint.torque
    cols: list = [joint.inertia, joint.damping, joint.forcing.amplitude, joint.forcing.frequency,
                  joint.forcing.phase, joint.forcing.offset, joint.gravity.mgl]
    if isinstance(law, PolynomialTorque):
        code = LAW_POLYNOMIAL
        cols += [law.a, law.y]
    else:
        code = LAW_CABLE
        g = law.geometry
        cols += [law.N, law.k, law.F0, g.l3, g.lam, g.lam1, g.length(np.zeros(np.shape(g.l3)))]
    shape = np.broadcast_shapes(extra_shape, *(np.shape(c) for c in cols))
    params = np.zeros(shape + (N_PARAMS,))
    for i, c in enumerate(cols):
        params[..., i] = c
    return PackedJoint(code, GRAVITY_CODES[joint.gravity.mode], params.reshape(-1, N_PARAMS), tuple(shape))


# --------------------------------------------------------------------------- the model, compiled

# the cable law's length and slope in plain floats, shared with the model's float path (torque.py)
_cable_length_and_slope = _jit()(cable_length_and_slope)


@_jit()
def joint_torque(law, p, d):
    """tau(d) of PolynomialTorque / CableTorque for the parameter row p."""
    if law == LAW_POLYNOMIAL:
        return p[P_LAW] * d + p[P_LAW + 1] * (d * d * d)
    n, k, f0 = p[P_LAW], p[P_LAW + 1], p[P_LAW + 2]
    length, j1 = _cable_length_and_slope(d, p[P_LAW + 3], p[P_LAW + 4], p[P_LAW + 5])
    return (n**2 * k * (length - p[P_LAW + 6]) + n * f0) * j1


@_jit()
def _rhs(law, grav, p, s, th, om, phase, inv_i):
    """PendulumJoint.rhs; with ``phase`` the same ODE in tau = w t (time s/w, derivative / w).

    The division by the inertia is a multiplication by ``inv_i`` = 1/inertia, taken once per case: a
    division is on the stage's dependency chain and costs several multiplications (with the divisions by
    w, sixteen per RK4 step made the kernel 1.5x a hand loop). Exact for inertia 1 (the normalised
    studies), rounding otherwise. The divisions by w stay: multiplying by 1/w changed a baseline study's
    settle count (ch4_fig4_4b_gravity_only, whirling: 129 -> 156 periods) through rounding alone."""
    w = p[P_FREQ]
    t = s / w if phase else s
    force = p[P_AMP] * math.cos(w * t + p[P_PHASE]) + p[P_OFFSET]
    if grav == 1:
        g = p[P_MGL] * math.sin(th)
    elif grav == 2:
        g = p[P_MGL] * (th - (th * th * th) / 6.0)
    else:
        g = 0.0
    acc = (force - p[P_DAMPING] * om - g - joint_torque(law, p, th)) * inv_i
    if phase:
        return om / w, acc / w
    return om, acc


def _lanes_kernel(law: int, grav: int) -> Callable:
    def kernel(params, inv_i, t, y, phase):
        n = params.shape[0]
        out = np.empty(2 * n)
        for i in range(n):
            out[i], out[n + i] = _rhs(law, grav, params[i], t, y[i], y[n + i], phase, inv_i[i])
        return out

    return jit_pair(kernel, law, grav, False)


_LANES: dict[tuple[int, int], Callable] = {}


def lanes_rhs(law: int, grav: int, params: np.ndarray, inv_i: np.ndarray, t: float, y: np.ndarray) -> np.ndarray:
    """PendulumJoint.rhs of n cases at time t for an adaptive solver's flat state [theta_0..n, omega_0..n].

    Why: scipy's solvers call the right-hand side once per stage; on Python floats that costs ~3 us a
    lane plus the call's own list handling (the damping identification: 85k calls, 60 % of its time).
    Same formula as ``_rhs`` (the inertia as a multiplication by ``inv_i``: rounding-level against the
    model's division). One compiled kernel per (law, gravity) pair, as the RK4 kernels: with the codes
    as run-time integers it compiled a second ``_rhs`` and ``joint_torque`` of its own; ``phase`` goes in
    as a run-time False, so the kernel calls the very ``_rhs`` the RK4 kernels compiled."""
    key = (int(law), int(grav))
    run = _LANES.get(key)
    if run is None:
        run = _LANES[key] = _lanes_kernel(*key)
    return run(params, inv_i, t, y, False)


@_jit()
def _rk4(law, grav, p, s, th, om, h, phase, inv_i):
    """rk4_step with the operation order of stepping.py."""
    a1, b1 = _rhs(law, grav, p, s, th, om, phase, inv_i)
    a2, b2 = _rhs(law, grav, p, s + 0.5 * h, th + 0.5 * h * a1, om + 0.5 * h * b1, phase, inv_i)
    a3, b3 = _rhs(law, grav, p, s + 0.5 * h, th + 0.5 * h * a2, om + 0.5 * h * b2, phase, inv_i)
    a4, b4 = _rhs(law, grav, p, s + h, th + h * a3, om + h * b3, phase, inv_i)
    return (th + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
            om + (h / 6.0) * (b1 + 2.0 * b2 + 2.0 * b3 + b4))


@_jit()
def _advance_case(law, grav, p, y, s0, base, nsteps, h, phase, bound, out, j):
    """Case j through intervals k: steps at s0[k] + (base[k] + i) h[k], i < nsteps[k]; the
    state after interval k goes to out[j, k]. A case past ``bound`` or non-finite stops,
    its later samples NaN (the numpy path would carry inf/NaN on)."""
    th, om = y[j, 0], y[j, 1]
    p_j = p[j]
    inv_i = 1.0 / p_j[P_INERTIA]
    for k in range(s0.shape[0]):
        if not (abs(th) <= bound and math.isfinite(om)):
            out[j, k, 0] = math.nan
            out[j, k, 1] = math.nan
            continue
        for i in range(nsteps[k]):
            th, om = _rk4(law, grav, p_j, s0[k] + (base[k] + i) * h[k], th, om, h[k], phase, inv_i)
        out[j, k, 0] = th
        out[j, k, 1] = om
    y[j, 0], y[j, 1] = th, om


# Entry kernels, one per (law, gravity, serial/parallel), built in Python on first use: the codes are closure
# constants, so the case loop of that one pair has the other branches removed (by LLVM: numba still types and
# lowers them, its branch pruning takes no literal integers; with the large cable code merely present in a
# runtime branch, the polynomial case ran 3x slower) and a process compiles or
# loads from the disk cache only the pairs it uses, each cached under its own name (``jit_pair``).
# Worker processes run serial and never build the parallel ones.

def _advance_kernel(law: int, grav: int, parallel: bool):
    loop = prange if parallel else range

    def kernel(p, y, s0, base, nsteps, h, phase, bound, out):
        for j in loop(p.shape[0]):
            _advance_case(law, grav, p, y, s0, base, nsteps, h, phase, bound, out, index(j))

    return jit_pair(kernel, law, grav, parallel)


_KERNELS: dict[tuple[int, int, bool], Callable] = {}


def advance_kernel(law: int, grav: int, parallel: bool) -> Callable:
    """The batch kernel for one law and gravity code, compiled (or loaded from the disk cache) on first use."""
    key = (int(law), int(grav), bool(parallel))
    if key not in _KERNELS:
        _KERNELS[key] = _advance_kernel(*key)
    return _KERNELS[key]


# --------------------------------------------------------------------------- drivers

def default_threads() -> int:
    """Threads for the case loop: CJOINT_NUMBA_THREADS if set; else 1 inside a worker process
    (the local and dask executors already give each core a process), else all cores."""
    env = os.environ.get("CJOINT_NUMBA_THREADS")
    if env:
        return max(1, int(env))
    if multiprocessing.parent_process() is not None or numba is None:
        return 1
    return numba.config.NUMBA_NUM_THREADS


# Threads pay off only for calls with enough work: waking the pool costs ~0.1 ms on an idle machine and
# milliseconds on a loaded one, while a Newton step of 40 lanes x 48 steps is ~0.3 ms of work (measured with
# benchmarks/bench_shooting.py at load 12: 40-lane Floquet 9.5 ms on 2 threads, 0.6 ms on 1).
PARALLEL_MIN_CASE_STEPS = 200_000


def parallel(threads: int | None, n_cases: int, case_steps: int) -> bool:
    """Whether a kernel call runs its cases on threads (setting numba's thread count if so): more than one
    thread allowed (``default_threads``), more than one case, and at least PARALLEL_MIN_CASE_STEPS of work."""
    threads = default_threads() if threads is None else threads
    if threads > 1 and n_cases > 1 and numba is not None and case_steps >= PARALLEL_MIN_CASE_STEPS:
        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
        return True
    return False


def _run(packed: PackedJoint, y: np.ndarray, s0: np.ndarray, base: np.ndarray, nsteps: np.ndarray,
         h: np.ndarray, phase: bool, bound: float, threads: int | None,
         check: Callable[[float], None] | None, times: np.ndarray) -> np.ndarray:
    """Advance all cases through the intervals, in blocks so that ``check(time)`` runs between
    blocks (deadline, Ctrl-C). y (n_cases, 2) is updated in place; returns (n_cases, n_int, 2)."""
    n_cases = packed.params.shape[0]
    out = np.empty((n_cases, s0.shape[0], 2))
    kernel = advance_kernel(packed.law, packed.gravity,
                            parallel(threads, n_cases, int(np.sum(nsteps, dtype=np.int64)) * n_cases))
    per_interval = max(1, int(np.max(nsteps, initial=1))) * max(1, n_cases)
    block = max(1, STEPS_PER_CALL // per_interval)
    for start in range(0, s0.shape[0], block):
        stop = min(start + block, s0.shape[0])
        chunk = np.empty((n_cases, stop - start, 2))
        kernel(packed.params, y, s0[start:stop], base[start:stop], nsteps[start:stop], h[start:stop], phase,
               bound, chunk)
        out[:, start:stop] = chunk
        if check is not None:
            check(float(times[stop]))
    return out


def grid_schedule(t_grid: np.ndarray, max_step: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per output interval: start time, step-index offset (0), step count and step, exactly as rk4_advance."""
    t_grid = np.asarray(t_grid, dtype=float)
    s0 = t_grid[:-1].copy()
    span = t_grid[1:] - s0
    n = np.maximum(1, np.ceil(span / max_step - 1e-12).astype(np.int64))
    return s0, np.zeros_like(n), n, span / n


def rk4_grid_batch(joint: PendulumJoint, t_grid: np.ndarray, y0: np.ndarray, max_step: float,
                   theta_bound: float = math.inf, threads: int | None = None,
                   check: Callable[[float], None] | None = None) -> np.ndarray:
    """``rk4_grid(joint.rhs, t_grid, y0, max_step)`` for a batched joint, compiled.

    y0 has shape (2,) or (2, n_cases); returns states (len(t_grid), 2, n_cases) like the
    numpy path (a case past ``theta_bound`` is NaN from the sample after it left).
    """
    y0 = np.asarray(y0, dtype=float).reshape(2, -1)
    if numba is None:  # same scheme, vectorised numpy
        return rk4_grid(joint.rhs, t_grid, np.array(np.broadcast_to(y0, (2,) + pack(joint, y0.shape[1:]).shape)),
                        max_step, check=None if check is None else (lambda t, y: check(t)))
    packed = pack(joint, y0.shape[1:])
    n_cases = packed.params.shape[0]
    y = np.broadcast_to(y0, (2, n_cases)).T.copy(order="C")  # writable, even for 1 case
    states = np.empty((len(t_grid), 2, n_cases))
    states[0] = y.T
    if len(t_grid) > 1:
        s0, base, n, h = grid_schedule(t_grid, max_step)
        states[1:] = np.moveaxis(_run(packed, y, s0, base, n, h, False, float(theta_bound), threads, check,
                                      np.asarray(t_grid, dtype=float)), 0, 2)
    return states


def rk4_forced_periods(joint: PendulumJoint, y0: np.ndarray, n_periods: int, steps_per_period: int,
                       sample_every: int = 1, tau0: float = 0.0, threads: int | None = None) -> np.ndarray:
    """Whole forcing periods of a batched joint in the forcing phase tau = w t, compiled.

    The scheme of ``runner.analysis.forced.phase_integration.integrate_periods(method='rk4')``: RK4 steps of
    h = 2 pi / steps_per_period in tau, step i at tau0 + i h. y0 has shape (2, *batch)
    (or (2,) for all cases); batch is the joint's broadcast parameter shape (it may also
    come from y0). Returns samples every ``sample_every`` steps, shape (n_out, 2, *batch)
    with n_out = n_periods * steps_per_period // sample_every + 1 and out[0] = y0; the
    state carried to the next call is out[-1].
    """
    if steps_per_period % sample_every:
        raise ValueError("sample_every must divide steps_per_period")
    y0 = np.asarray(y0, dtype=float)
    packed = pack(joint, y0.shape[1:])
    shape = packed.shape
    if np.any(packed.params[:, P_FREQ] <= 0):
        raise ValueError("a periodic steady state needs a forcing frequency > 0")
    n_cases = packed.params.shape[0]
    if y0.ndim == 1:  # one state for every case
        y0 = y0.reshape((2,) + (1,) * len(shape))
    n_out = int(n_periods) * int(steps_per_period) // sample_every
    h = 2.0 * np.pi / steps_per_period
    if numba is None:
        return numpy_forced_periods(joint, np.array(np.broadcast_to(y0, (2,) + shape)), n_out * sample_every,
                                     sample_every, h, tau0)
    y = np.broadcast_to(y0, (2,) + shape).reshape(2, n_cases).T.copy(order="C")  # writable, even for 1 case
    out = np.empty((n_out + 1, 2, n_cases))
    out[0] = y.T
    if n_out:
        s0 = np.full(n_out, float(tau0))
        base = sample_every * np.arange(n_out, dtype=np.int64)
        counts = np.full(n_out, sample_every, dtype=np.int64)
        states = _run(packed, y, s0, base, counts, np.full(n_out, h), True, math.inf, threads, None,
                      tau0 + h * sample_every * np.arange(n_out + 1))
        out[1:] = np.moveaxis(states, 0, 2)
    return out.reshape((n_out + 1, 2) + shape)


def numpy_forced_periods(joint: PendulumJoint, y: np.ndarray, n_steps: int, sample_every: int, h: float,
                          tau0: float) -> np.ndarray:
    """The same steps with the vectorised numpy rk4_step: the fallback without numba, and the path for
    joints the kernels do not cover (any PendulumJoint with a ``forcing.frequency``)."""
    omega = np.asarray(joint.forcing.frequency, dtype=float)
    out = np.empty((n_steps // sample_every + 1,) + y.shape)
    out[0] = y
    for i in range(n_steps):
        y = rk4_step(lambda tau, s: joint.rhs(tau / omega, s) / omega, tau0 + i * h, y, h)
        if (i + 1) % sample_every == 0:
            out[(i + 1) // sample_every] = y
    return out


def ready_target() -> None:
    """Initialise numba's CPU target context (its registry of typing and lowering implementations), which
    numba otherwise does on a process's first compile or cache load (~0.4 s). The runner's forkserver calls
    it so that its forked workers inherit it (runner/kinds/_preload.py): it starts no thread and compiles
    nothing, so a cold cache costs nothing more there (tests/test_preload_numba.py)."""
    if numba is not None:
        from numba.core.registry import cpu_target

        cpu_target.target_context.refresh()


def warm_up(threads: int | None = None) -> None:
    """Compile (or load from the disk cache) the kernel of the default joint (polynomial law, exact gravity)
    now, not inside the first timed call."""
    joint = PendulumJoint(inertia=np.ones(2), forcing=Harmonic(1.0, 1.0))
    rk4_grid_batch(joint, np.array([0.0, 0.1]), np.zeros(2), 0.05, threads=threads)
