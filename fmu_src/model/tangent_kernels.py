"""The numba kernels of ``compiled_tangent``: per case, and batch entries per (law, gravity) pair built lazily.

Each case kernel advances one case in place through whole forcing periods with the step
functions of ``tangent_math``; the drivers in ``compiled_tangent`` pack the batch, call
these and shape the results. Without numba these functions are never called.
"""

from __future__ import annotations

import math

from . import tangent_math
from .compiled import _jit, index, jit_pair, numba, prange

# the steps' numba twins (plain Python without numba: these kernels are then never called)
_steps = tangent_math.compiled_copies() if numba is not None else vars(tangent_math)
step_state, step_tangent, step_matrix = _steps["step_state"], _steps["step_tangent"], _steps["step_matrix"]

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


# Entry kernels: one per (kind, law, gravity, serial/parallel), built in Python on first use. The law and
# gravity codes are closure constants, so the case kernel of that one pair has the other branches removed (by
# LLVM, after numba typed them all; with the branches present a step is a function call, ~2x slower) and LLVM
# inlines it.
# A kernel that dispatched on the codes inside compiled code would compile all six pairs on its first call
# (121 s for monodromy on a cold cache at load 10); here a study pays only for the pairs it uses. The disk
# cache keys a closure by its cell contents as well. Choosing in Python costs
# a dictionary look-up (numba.literally at the entry would re-type every call: ~30 ms each, which shooting
# would pay per Newton iteration). Each pair is cached under its own name (``compiled.jit_pair``).

def _strobe_kernel(law: int, grav: int, parallel: bool):
    loop = prange if parallel else range

    def kernel(q, y, tab, spp, h, nper, extent_from, points, lo, hi):
        for j in loop(q.shape[0]):
            strobe_case(law, grav, q[j], y, tab, spp, h, nper, extent_from, points, lo, hi, index(j))

    return jit_pair(kernel, law, grav, parallel)


def _lyapunov_kernel(law: int, grav: int, parallel: bool):
    loop = prange if parallel else range

    def kernel(q, y, tv, tab, spp, h, nper, logs):
        for j in loop(q.shape[0]):
            lyapunov_case(law, grav, q[j], y, tv, tab, spp, h, nper, logs, index(j))

    return jit_pair(kernel, law, grav, parallel)


def _monodromy_kernel(law: int, grav: int, parallel: bool):
    loop = prange if parallel else range

    def kernel(q, y, nper, tab, spp, h, mats):
        for j in loop(q.shape[0]):
            monodromy_case(law, grav, q[j], y, nper, tab, spp, h, mats, index(j))

    return jit_pair(kernel, law, grav, parallel)


_MAKERS = {"strobe": _strobe_kernel, "lyapunov": _lyapunov_kernel, "monodromy": _monodromy_kernel}
_KERNELS: dict[tuple[str, int, int, bool], object] = {}


def kernel(kind: str, law: int, grav: int, parallel: bool):
    """The batch kernel of ``kind`` ("strobe", "lyapunov", "monodromy") for one law and gravity code.

    Compiled (or loaded from numba's disk cache) on its first call in a process; worker
    processes run serial and never compile the parallel ones.
    """
    key = (kind, int(law), int(grav), bool(parallel))
    if key not in _KERNELS:
        _KERNELS[key] = _MAKERS[kind](*key[1:])
    return _KERNELS[key]
