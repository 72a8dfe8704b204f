"""Arithmetic of the compiled tangent kernels: one RK4 stage of the forced PendulumJoint and its
linearisation, in the forcing phase tau = w t, with every division and forcing cosine precomputed.

Why a module of its own: ``compiled_tangent`` drives these functions per case under numba and,
without numba, over whole batches with numpy. They are written once for both: only numpy
ufuncs and arithmetic, no scalar-only calls, so the same code runs on floats (compiled: the numba
twins of ``compiled_copies``) and on arrays of cases (plain Python).

Coefficient table (``coefficients``): every term of the equation of motion divided by I w,
so that a stage is d theta/d tau = omega / w and
d omega/d tau = FC cos(tau) - FS sin(tau) + OFF - B' omega - G'(theta) - tau'(theta),
with FC = A cos(phase) / (I w), FS = A sin(phase) / (I w): the forcing needs only cos and
sin of the stage phase, which are the same for every case and every period (a table).
"""

from __future__ import annotations

import types
from typing import Callable

import numpy as np

from . import compiled as _c

_JITABLE: dict[str, tuple[Callable, str]] = {}


def _jitable(f=None, *, inline: str = "never"):
    """Plain Python when called from Python (arrays of cases); ``compiled_copies`` gives its numba twin.

    ``inline="always"`` (the RK4 steps, straight-line code) splices the step into the kernel's loop at
    numba's level, which LLVM alone does not do for steps with a sine (a call per step, ~30% slower).
    """
    def wrap(fn):
        _JITABLE[fn.__name__] = (fn, inline)
        return fn

    return wrap if f is None else wrap(f)


# Columns of the coefficient table (per case). Polynomial: a', y', 3 y'. Cable: N^2 k', N F0', l3, lam, lam1, l(0).
Q_IW, Q_B, Q_FC, Q_FS, Q_OFF, Q_G, Q_G6, Q_G2 = range(8)
Q_LAW = 8
N_Q = 14


def coefficients(params: np.ndarray, law: int) -> np.ndarray:
    """The kernels' table (n_cases, N_Q) from compiled.pack's parameter table (n_cases, N_PARAMS)."""
    p = np.asarray(params, dtype=float)
    scale = 1.0 / (p[:, _c.P_INERTIA] * p[:, _c.P_FREQ])
    q = np.zeros((p.shape[0], N_Q))
    q[:, Q_IW] = 1.0 / p[:, _c.P_FREQ]
    q[:, Q_B] = p[:, _c.P_DAMPING] * scale
    q[:, Q_FC] = p[:, _c.P_AMP] * np.cos(p[:, _c.P_PHASE]) * scale
    q[:, Q_FS] = p[:, _c.P_AMP] * np.sin(p[:, _c.P_PHASE]) * scale
    q[:, Q_OFF] = p[:, _c.P_OFFSET] * scale
    q[:, Q_G] = p[:, _c.P_MGL] * scale
    q[:, Q_G6] = q[:, Q_G] / 6.0
    q[:, Q_G2] = q[:, Q_G] / 2.0
    lp = p[:, _c.P_LAW:]
    if law == _c.LAW_POLYNOMIAL:
        q[:, Q_LAW] = lp[:, 0] * scale
        q[:, Q_LAW + 1] = lp[:, 1] * scale
        q[:, Q_LAW + 2] = 3.0 * lp[:, 1] * scale
    else:
        n, k, f0 = lp[:, 0], lp[:, 1], lp[:, 2]
        q[:, Q_LAW] = n**2 * k * scale
        q[:, Q_LAW + 1] = n * f0 * scale
        q[:, Q_LAW + 2:Q_LAW + 6] = lp[:, 3:7]  # l3, lam, lam1, l(0)
    return q


def forcing_table(tau0: float, steps_per_period: int) -> np.ndarray:
    """cos and sin of the RK4 stage phases tau0 + m h / 2, m = 0 .. 2 spp, shape (2 spp + 1, 2).

    One period covers every stage of every period: in the forcing phase the period is exactly
    2 pi for all cases, so the kernels compute no forcing cosine at all.
    """
    h = 2.0 * np.pi / steps_per_period
    tau = tau0 + 0.5 * h * np.arange(2 * steps_per_period + 1)
    return np.ascontiguousarray(np.stack([np.cos(tau), np.sin(tau)], axis=1))


@_jitable
def cable_length_derivatives(th, l3, lam, lam1):
    """Cable length l(th) of CableGeometry.length and its first two derivatives, by hand.

    Each square root r = sqrt(R) gives r' = R'/(2r), r'' = (R''/2 - r'^2)/r; each quotient
    u = U/r gives u'' = (U'' - 2u'r' - u r'')/r; acos(u)'' = -(u'' + u'^2 u/(1 - u^2))/sqrt(1 - u^2).
    """
    l1 = lam * l3
    a = 4.0 * lam1 * l3
    s = np.sin(th)
    c = np.cos(th)
    l2sq = l1 * l1 + l3 * l3 - 2.0 * l1 * l3 * c
    dl2sq = 2.0 * l1 * l3 * s
    d2l2sq = 2.0 * l1 * l3 * c
    als = a * l1 * s
    alc = a * l1 * c
    db = np.sqrt(l2sq - als)
    eg = np.sqrt(l2sq + als)
    lm = np.sqrt(4.0 * (l2sq - als) + a * a)
    lp = np.sqrt(4.0 * (l2sq + als) + a * a)
    idb, ieg, ilm, ilp = 1.0 / db, 1.0 / eg, 1.0 / lm, 1.0 / lp
    p1, p2 = dl2sq - alc, d2l2sq + als  # (l2sq - als)' and ''
    r1, r2 = dl2sq + alc, d2l2sq - als  # (l2sq + als)' and ''
    db1 = 0.5 * p1 * idb
    db2 = (0.5 * p2 - db1 * db1) * idb
    eg1 = 0.5 * r1 * ieg
    eg2 = (0.5 * r2 - eg1 * eg1) * ieg
    lm1 = 2.0 * p1 * ilm
    lm2 = (2.0 * p2 - lm1 * lm1) * ilm
    lp1 = 2.0 * r1 * ilp
    lp2 = (2.0 * r2 - lp1 * lp1) * ilp
    l1s, l1c = 2.0 * l1 * s, 2.0 * l1 * c
    u1, u2 = (a - l1s) * ilm, a * ilm
    v1, v2 = (a + l1s) * ilp, a * ilp
    u1d = (-l1c - u1 * lm1) * ilm
    u1dd = (l1s - 2.0 * u1d * lm1 - u1 * lm2) * ilm
    u2d = -u2 * lm1 * ilm
    u2dd = (-2.0 * u2d * lm1 - u2 * lm2) * ilm
    v1d = (l1c - v1 * lp1) * ilp
    v1dd = (-l1s - 2.0 * v1d * lp1 - v1 * lp2) * ilp
    v2d = -v2 * lp1 * ilp
    v2dd = (-2.0 * v2d * lp1 - v2 * lp2) * ilp
    q1, q2, q3, q4 = 1.0 - u1 * u1, 1.0 - u2 * u2, 1.0 - v1 * v1, 1.0 - v2 * v2
    w1, w2, w3, w4 = 1.0 / np.sqrt(q1), 1.0 / np.sqrt(q2), 1.0 / np.sqrt(q3), 1.0 / np.sqrt(q4)
    beta = np.arccos(u1) - np.arccos(u2) + 0.5 * np.pi
    gamma = np.arccos(v1) - np.arccos(v2) + 0.5 * np.pi
    beta1 = -u1d * w1 + u2d * w2
    gamma1 = -v1d * w3 + v2d * w4
    beta2 = -(u1dd + u1d * u1d * u1 / q1) * w1 + (u2dd + u2d * u2d * u2 / q2) * w2
    gamma2 = -(v1dd + v1d * v1d * v1 / q3) * w3 + (v2dd + v2d * v2d * v2 / q4) * w4
    length = 0.5 * a * (beta + gamma) + db + eg
    return length, 0.5 * a * (beta1 + gamma1) + db1 + eg1, 0.5 * a * (beta2 + gamma2) + db2 + eg2


@_jitable
def stage(law, grav, q, th, om, cs, sn):
    """(d theta/d tau, d omega/d tau, K) at one stage; K = (tau'(th) + G'(th)) / (I w) is the
    stiffness of the variational equation. A caller that ignores K pays nothing for it once
    compiled (dead code); the same expressions give the state whatever the caller."""
    force = q[Q_FC] * cs - q[Q_FS] * sn + q[Q_OFF]
    if grav == 1:
        g = q[Q_G] * np.sin(th)
        gk = q[Q_G] * np.cos(th)
    elif grav == 2:
        th2 = th * th
        g = th * (q[Q_G] - q[Q_G6] * th2)
        gk = q[Q_G] - q[Q_G2] * th2
    else:
        g = 0.0
        gk = 0.0
    if law == 0:  # compiled.LAW_POLYNOMIAL
        th2 = th * th
        t = th * (q[Q_LAW] + q[Q_LAW + 1] * th2)
        tk = q[Q_LAW] + q[Q_LAW + 2] * th2
    else:
        ln, l1, l2 = cable_length_derivatives(th, q[Q_LAW + 2], q[Q_LAW + 3], q[Q_LAW + 4])
        f = q[Q_LAW] * (ln - q[Q_LAW + 5]) + q[Q_LAW + 1]
        t = f * l1
        tk = q[Q_LAW] * l1 * l1 + f * l2
    return om * q[Q_IW], force - q[Q_B] * om - g - t, gk + tk


@_jitable(inline="always")
def step_state(law, grav, q, th, om, h, tab, m):
    """One RK4 step of the state at stage phases tab[m], tab[m + 1], tab[m + 2] (m = 2 i)."""
    hh, h6 = 0.5 * h, h / 6.0
    a1, b1, _ = stage(law, grav, q, th, om, tab[m, 0], tab[m, 1])
    a2, b2, _ = stage(law, grav, q, th + hh * a1, om + hh * b1, tab[m + 1, 0], tab[m + 1, 1])
    a3, b3, _ = stage(law, grav, q, th + hh * a2, om + hh * b2, tab[m + 1, 0], tab[m + 1, 1])
    a4, b4, _ = stage(law, grav, q, th + h * a3, om + h * b3, tab[m + 2, 0], tab[m + 2, 1])
    return th + h6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4), om + h6 * (b1 + 2.0 * b2 + 2.0 * b3 + b4)


@_jitable(inline="always")
def step_tangent(law, grav, q, th, om, v, u, h, tab, m):
    """One RK4 step of the state and one tangent vector (v, u) = (d theta, d omega).

    RK4 of the joined system: the tangent step is the exact derivative of the state's RK4
    map (what Newton shooting needs), not merely an approximation of the flow's derivative.
    """
    hh, h6 = 0.5 * h, h / 6.0
    iw, b = q[Q_IW], q[Q_B]
    a1, b1, k1 = stage(law, grav, q, th, om, tab[m, 0], tab[m, 1])
    c1, d1 = u * iw, -(k1 * v) - b * u
    v2, u2 = v + hh * c1, u + hh * d1
    a2, b2, k2 = stage(law, grav, q, th + hh * a1, om + hh * b1, tab[m + 1, 0], tab[m + 1, 1])
    c2, d2 = u2 * iw, -(k2 * v2) - b * u2
    v3, u3 = v + hh * c2, u + hh * d2
    a3, b3, k3 = stage(law, grav, q, th + hh * a2, om + hh * b2, tab[m + 1, 0], tab[m + 1, 1])
    c3, d3 = u3 * iw, -(k3 * v3) - b * u3
    v4, u4 = v + h * c3, u + h * d3
    a4, b4, k4 = stage(law, grav, q, th + h * a3, om + h * b3, tab[m + 2, 0], tab[m + 2, 1])
    c4, d4 = u4 * iw, -(k4 * v4) - b * u4
    return (th + h6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4), om + h6 * (b1 + 2.0 * b2 + 2.0 * b3 + b4),
            v + h6 * (c1 + 2.0 * c2 + 2.0 * c3 + c4), u + h6 * (d1 + 2.0 * d2 + 2.0 * d3 + d4))


@_jitable(inline="always")
def step_matrix(law, grav, q, th, om, x11, x21, x12, x22, h, tab, m):
    """One RK4 step of the state and the fundamental matrix X (columns (x11, x21), (x12, x22))."""
    hh, h6 = 0.5 * h, h / 6.0
    iw, b = q[Q_IW], q[Q_B]
    a1, b1, k1 = stage(law, grav, q, th, om, tab[m, 0], tab[m, 1])
    e1, f1, g1, j1 = x21 * iw, -(k1 * x11) - b * x21, x22 * iw, -(k1 * x12) - b * x22
    a2, b2, k2 = stage(law, grav, q, th + hh * a1, om + hh * b1, tab[m + 1, 0], tab[m + 1, 1])
    y11, y21, y12, y22 = x11 + hh * e1, x21 + hh * f1, x12 + hh * g1, x22 + hh * j1
    e2, f2, g2, j2 = y21 * iw, -(k2 * y11) - b * y21, y22 * iw, -(k2 * y12) - b * y22
    a3, b3, k3 = stage(law, grav, q, th + hh * a2, om + hh * b2, tab[m + 1, 0], tab[m + 1, 1])
    y11, y21, y12, y22 = x11 + hh * e2, x21 + hh * f2, x12 + hh * g2, x22 + hh * j2
    e3, f3, g3, j3 = y21 * iw, -(k3 * y11) - b * y21, y22 * iw, -(k3 * y12) - b * y22
    a4, b4, k4 = stage(law, grav, q, th + h * a3, om + h * b3, tab[m + 2, 0], tab[m + 2, 1])
    y11, y21, y12, y22 = x11 + h * e3, x21 + h * f3, x12 + h * g3, x22 + h * j3
    e4, f4, g4, j4 = y21 * iw, -(k4 * y11) - b * y21, y22 * iw, -(k4 * y12) - b * y22
    return (th + h6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4), om + h6 * (b1 + 2.0 * b2 + 2.0 * b3 + b4),
            x11 + h6 * (e1 + 2.0 * e2 + 2.0 * e3 + e4), x21 + h6 * (f1 + 2.0 * f2 + 2.0 * f3 + f4),
            x12 + h6 * (g1 + 2.0 * g2 + 2.0 * g3 + g4), x22 + h6 * (j1 + 2.0 * j2 + 2.0 * j3 + j4))


def compiled_copies() -> dict[str, Callable]:
    """numba functions of the ``_jitable`` functions above, by name, whose calls to each other go to each
    other's compiled copy: each is ``numba.njit`` on a copy of the Python function with globals that name
    the compiled copies. A kernel passes the law and gravity codes as constants, so each pair compiles
    its own small ``stage`` (the other branches removed by LLVM); the steps (inline="always") are spliced into
    the kernel's untyped code and typed there once.

    Why not numba's ``overload`` (as before): an overload with inline="always" compiles the whole step
    to machine code once to learn its type, never uses that code, and then types it again for the
    splice; ``stage`` compiled twice per signature. That doubled the tangent kernels' cold compile."""
    import numba

    scope = dict(globals())
    copies: dict[str, Callable] = {}
    for name, (fn, inline) in _JITABLE.items():
        twin = types.FunctionType(fn.__code__, scope, fn.__name__, fn.__defaults__, fn.__closure__)
        twin.__qualname__, twin.__doc__ = fn.__qualname__, fn.__doc__
        # inlined functions are compiled only as part of their callers (whose cache holds them)
        copies[name] = scope[name] = numba.njit(inline=inline, cache=inline == "never", nogil=True,
                                                error_model="numpy")(twin)
    return copies
