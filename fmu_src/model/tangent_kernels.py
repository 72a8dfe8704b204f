"""The numba kernels of ``compiled_tangent``: per case, per (law, gravity) pair, serial and parallel.

Each case kernel advances one case in place through whole forcing periods with the step
functions of ``tangent_math``; the drivers in ``compiled_tangent`` pack the batch, call
these and shape the results. Without numba these functions are never called.
"""

from __future__ import annotations

import math

from .compiled import _jit, prange
from .tangent_math import step_matrix, step_state, step_tangent

# --------------------------------------------------------------------------- per-case kernels

@_jit()
def strobe_case(law, grav, q, y, tab, spp, h, nper, extent_from, points, lo, hi, j):
    """nper periods of case j's state; points[j, k] after period k; lo/hi[j] folded from the start
    of period ``extent_from`` on (relative to this call; negative: already folding)."""
    th, om = y[j, 0], y[j, 1]
    for k in range(nper):
        if not (math.isfinite(th) and math.isfinite(om)):
            th = om = math.nan
            lo[j, 0] = lo[j, 1] = hi[j, 0] = hi[j, 1] = math.nan
            points[j, k, 0] = points[j, k, 1] = math.nan
            continue
        track = k >= extent_from
        if k == extent_from:
            lo[j, 0], hi[j, 0] = min(lo[j, 0], th), max(hi[j, 0], th)
            lo[j, 1], hi[j, 1] = min(lo[j, 1], om), max(hi[j, 1], om)
        for i in range(spp):
            th, om = step_state(law, grav, q, th, om, h, tab, 2 * i)
            if track:
                if th < lo[j, 0]:
                    lo[j, 0] = th
                if th > hi[j, 0]:
                    hi[j, 0] = th
                if om < lo[j, 1]:
                    lo[j, 1] = om
                if om > hi[j, 1]:
                    hi[j, 1] = om
        points[j, k, 0], points[j, k, 1] = th, om
    if not (math.isfinite(th) and math.isfinite(om)):
        lo[j, 0] = lo[j, 1] = hi[j, 0] = hi[j, 1] = math.nan
    y[j, 0], y[j, 1] = th, om


@_jit()
def lyapunov_case(law, grav, q, y, tv, tab, spp, h, nper, logs, j):
    """nper periods of case j with one tangent vector, renormalised after each period; logs[j, k] = ln growth."""
    th, om, v, u = y[j, 0], y[j, 1], tv[j, 0], tv[j, 1]
    for k in range(nper):
        if not (math.isfinite(th) and math.isfinite(om) and math.isfinite(v) and math.isfinite(u)):
            th = om = v = u = math.nan
            logs[j, k] = math.nan
            continue
        for i in range(spp):
            th, om, v, u = step_tangent(law, grav, q, th, om, v, u, h, tab, 2 * i)
        norm = math.sqrt(v * v + u * u)
        logs[j, k] = math.log(norm)
        inv = 1.0 / norm
        v, u = v * inv, u * inv
    y[j, 0], y[j, 1], tv[j, 0], tv[j, 1] = th, om, v, u


@_jit()
def monodromy_case(law, grav, q, y, nper, tab, spp, h, mats, j):
    """nper[j] periods of case j with its fundamental matrix from the identity; mats[j] = X."""
    th, om = y[j, 0], y[j, 1]
    x11, x21, x12, x22 = 1.0, 0.0, 0.0, 1.0
    for _ in range(nper[j]):
        if not (math.isfinite(th) and math.isfinite(om)):
            break
        for i in range(spp):
            th, om, x11, x21, x12, x22 = step_matrix(law, grav, q, th, om, x11, x21, x12, x22, h, tab, 2 * i)
    if not (math.isfinite(th) and math.isfinite(om)):
        th = om = x11 = x21 = x12 = x22 = math.nan
    y[j, 0], y[j, 1] = th, om
    mats[j, 0, 0], mats[j, 0, 1], mats[j, 1, 0], mats[j, 1, 1] = x11, x12, x21, x22


# One case with the law and gravity codes as constants: each (law, gravity) pair compiles its own
# case kernel, in which the step functions lose the other branches and LLVM inlines them (with the
# branches present a step is a function call and the kernel ran ~2x slower). Dispatching here, not
# with numba.literally at the Python entry, keeps a call's overhead at microseconds (literally
# re-types every call from Python: ~30 ms each, which shooting would pay per Newton iteration).

@_jit()
def strobe_one(law, grav, q, y, tab, spp, h, nper, extent_from, points, lo, hi, j):
    if law == 0:
        if grav == 0:
            strobe_case(0, 0, q, y, tab, spp, h, nper, extent_from, points, lo, hi, j)
        elif grav == 1:
            strobe_case(0, 1, q, y, tab, spp, h, nper, extent_from, points, lo, hi, j)
        else:
            strobe_case(0, 2, q, y, tab, spp, h, nper, extent_from, points, lo, hi, j)
    elif grav == 0:
        strobe_case(1, 0, q, y, tab, spp, h, nper, extent_from, points, lo, hi, j)
    elif grav == 1:
        strobe_case(1, 1, q, y, tab, spp, h, nper, extent_from, points, lo, hi, j)
    else:
        strobe_case(1, 2, q, y, tab, spp, h, nper, extent_from, points, lo, hi, j)


@_jit()
def lyapunov_one(law, grav, q, y, tv, tab, spp, h, nper, logs, j):
    if law == 0:
        if grav == 0:
            lyapunov_case(0, 0, q, y, tv, tab, spp, h, nper, logs, j)
        elif grav == 1:
            lyapunov_case(0, 1, q, y, tv, tab, spp, h, nper, logs, j)
        else:
            lyapunov_case(0, 2, q, y, tv, tab, spp, h, nper, logs, j)
    elif grav == 0:
        lyapunov_case(1, 0, q, y, tv, tab, spp, h, nper, logs, j)
    elif grav == 1:
        lyapunov_case(1, 1, q, y, tv, tab, spp, h, nper, logs, j)
    else:
        lyapunov_case(1, 2, q, y, tv, tab, spp, h, nper, logs, j)


@_jit()
def monodromy_one(law, grav, q, y, nper, tab, spp, h, mats, j):
    if law == 0:
        if grav == 0:
            monodromy_case(0, 0, q, y, nper, tab, spp, h, mats, j)
        elif grav == 1:
            monodromy_case(0, 1, q, y, nper, tab, spp, h, mats, j)
        else:
            monodromy_case(0, 2, q, y, nper, tab, spp, h, mats, j)
    elif grav == 0:
        monodromy_case(1, 0, q, y, nper, tab, spp, h, mats, j)
    elif grav == 1:
        monodromy_case(1, 1, q, y, nper, tab, spp, h, mats, j)
    else:
        monodromy_case(1, 2, q, y, nper, tab, spp, h, mats, j)


# Case loops, serial and parallel (worker processes use the serial ones and never compile the others).

@_jit()
def strobe_serial(law, grav, q, y, tab, spp, h, nper, extent_from, points, lo, hi):
    for j in range(q.shape[0]):
        strobe_one(law, grav, q[j], y, tab, spp, h, nper, extent_from, points, lo, hi, j)


@_jit(parallel=True)
def strobe_parallel(law, grav, q, y, tab, spp, h, nper, extent_from, points, lo, hi):
    for j in prange(q.shape[0]):
        strobe_one(law, grav, q[j], y, tab, spp, h, nper, extent_from, points, lo, hi, j)


@_jit()
def lyapunov_serial(law, grav, q, y, tv, tab, spp, h, nper, logs):
    for j in range(q.shape[0]):
        lyapunov_one(law, grav, q[j], y, tv, tab, spp, h, nper, logs, j)


@_jit(parallel=True)
def lyapunov_parallel(law, grav, q, y, tv, tab, spp, h, nper, logs):
    for j in prange(q.shape[0]):
        lyapunov_one(law, grav, q[j], y, tv, tab, spp, h, nper, logs, j)


@_jit()
def monodromy_serial(law, grav, q, y, nper, tab, spp, h, mats):
    for j in range(q.shape[0]):
        monodromy_one(law, grav, q[j], y, nper, tab, spp, h, mats, j)


@_jit(parallel=True)
def monodromy_parallel(law, grav, q, y, nper, tab, spp, h, mats):
    for j in prange(q.shape[0]):
        monodromy_one(law, grav, q[j], y, nper, tab, spp, h, mats, j)
