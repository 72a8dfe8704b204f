"""The lanes of a regime map (runner.kinds.regime_map): each through transient and window in one pass of
the compiled tangent kernels, its period read as forced_response reads it, then its exponent.

Why apart from the kind: the kind's module holds the study schema and the table; this one the
numerics over lanes, which take any batched joint (``joint_of(lane indices)``) and initial states.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fmu_src.model import compiled_tangent as ct

from ..analysis.classify import first_repeat
from ..analysis.lyapunov import running_convergence
from ..analysis.forced.poincare import stroboscopic_period
from ..backends.base import check_deadline
from .forced_response import ForcedIntegrationSpec

CHUNK_LANES = 4096  # lanes per kernel pass: bounds the stroboscopic record (~6 kB a lane at the Ch. 4 settings)


@dataclass(frozen=True)
class LaneResults:
    """Per lane (flat): the period (NaN: none up to max_period), the exponent and its record, the amplitude."""

    period: np.ndarray
    mismatch: np.ndarray
    settled_at: np.ndarray  # first stroboscopic index from which the period repeats (NaN: no period)
    exponent: np.ndarray  # [1/s]; NaN without an exponent (lyapunov_periods 0, escaped)
    spread: np.ndarray
    converged: np.ndarray
    method: np.ndarray  # "floquet", "benettin" or "none" per lane
    amplitude: np.ndarray  # half peak-to-peak of theta over the window's steps [rad]
    strobe: np.ndarray  # (2, n) the last stroboscopic point
    escaped: np.ndarray

    @property
    def chaotic(self) -> np.ndarray:
        return (self.exponent > 0) & self.converged


def _deadline(start: int):
    return lambda done: check_deadline(start + done, "forcing period", "periods")


def classify_lanes(joint_of, y0: np.ndarray, spec: ForcedIntegrationSpec, threads: int | None = None
                   ) -> LaneResults:
    """Every lane through transient and window (one kernel pass), classified; then its exponent.

    ``joint_of(index array)`` gives the batched joint of those lanes; ``y0`` (2, n).
    """
    n = y0.shape[1]
    res = {k: np.full(n, np.nan) for k in ("period", "mismatch", "settled_at", "exponent", "spread", "amplitude")}
    converged, escaped = np.zeros(n, bool), np.zeros(n, bool)
    method, strobe = np.full(n, "none", dtype=object), np.full((2, n), np.nan)
    t, w, spp = spec.transient_periods, spec.window_periods, spec.steps_per_period
    for start in range(0, n, CHUNK_LANES):
        lanes = np.arange(start, min(n, start + CHUNK_LANES))
        with np.errstate(over="ignore", invalid="ignore"):
            s = ct.stroboscopic(joint_of(lanes), y0[:, lanes], t + w, spp, extent_from=t, threads=threads,
                                check=_deadline(0))
        extent = np.atleast_1d(s.extent)
        points = s.points.reshape(s.points.shape[:2] + (-1,))
        found = np.zeros(lanes.size, dtype=int)
        for j, lane in enumerate(lanes):
            history = points[:, :, j]
            finite = bool(np.all(np.isfinite(history[t:]))) and bool(np.isfinite(extent[j]))
            per = stroboscopic_period(history[t:], float(extent[j]) if finite else 0.0, spec.max_period,
                                      spec.period_rtol)
            escaped[lane] = not finite
            res["mismatch"][lane] = per.mismatch
            if per.period is not None:
                found[j] = per.period
                res["period"][lane] = per.period
                res["settled_at"][lane] = first_repeat(history, per.period, spec.period_rtol * per.scale)
        res["amplitude"][lanes] = 0.5 * (s.high.reshape(2, -1)[0] - s.low.reshape(2, -1)[0])
        strobe[:, lanes] = points[-1]
        if spec.lyapunov_periods:
            _exponents(joint_of, lanes, points[-1], found, escaped[lanes], spec, threads, res, converged, method)
    res["amplitude"][escaped] = np.nan
    return LaneResults(res["period"], res["mismatch"], res["settled_at"], res["exponent"], res["spread"], converged,
                       method, res["amplitude"], strobe, escaped)


def _exponents(joint_of, lanes: np.ndarray, state: np.ndarray, found: np.ndarray, escaped: np.ndarray,
               spec: ForcedIntegrationSpec, threads, res: dict, converged: np.ndarray, method: np.ndarray) -> None:
    """Floquet for the periodic lanes, Benettin for the rest (not the escaped), written into ``res``."""
    spp = spec.steps_per_period
    periodic = found > 0
    if periodic.any():
        idx = lanes[periodic]
        joint = joint_of(idx)
        mono = ct.monodromy(joint, state[:, periodic], found[periodic], spp, threads=threads)
        res["exponent"][idx] = np.atleast_1d(ct.floquet_exponent(joint, mono, found[periodic]))
        res["spread"][idx] = 0.0
        converged[idx], method[idx] = True, "floquet"
    rest = ~periodic & ~escaped
    if rest.any():
        idx = lanes[rest]
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            lyap = ct.lyapunov(joint_of(idx), state[:, rest], spec.lyapunov_periods, spp, threads=threads,
                               check=_deadline(spec.transient_periods + spec.window_periods))
        running = np.asarray(lyap.running).reshape(spec.lyapunov_periods, -1)
        res["exponent"][idx], res["spread"][idx], converged[idx] = running_convergence(running)  # as largest_lyapunov
        method[idx] = "benettin"


def response_labels(r: LaneResults) -> list[str]:
    """forced_response's words: 'period-p', 'chaotic' (converged positive exponent), 'not periodic'; and
    'escaped' for a lane whose state left every bound (not finite)."""
    out = []
    for p, c, e in zip(r.period, r.chaotic, r.escaped):
        out.append("escaped" if e else f"period-{int(p)}" if np.isfinite(p) else ("chaotic" if c else "not periodic"))
    return out
