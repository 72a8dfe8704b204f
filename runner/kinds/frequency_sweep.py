"""Steady-state frequency response from time integration, swept up and down, beside harmonic balance.

One case is one sweep: the forcing frequency steps through a grid upward and downward,
the state carried from each frequency to the next (runner.analysis.forced.sweep.
frequency_sweep: both directions, and every case of a study, advance as one RK4 batch).
At each frequency the response settles (adaptively, to a stated tolerance, at most a
stated number of periods; the carried state is first moved along the branch by a secant
predictor, the slow-sweep limit; transients the flow is already ending are finished by
Newton shooting on the stroboscopic map, accepted only for a stable orbit close to the state),
then its half peak-to-peak amplitude, first-harmonic amplitude
and phase lag are measured. Where the two directions disagree the response is
multi-valued (hysteresis); the jump of each direction is at the edge of that interval.

The case file is a long table, one row per point of a curve: ``curve`` is
``sweep_up``/``sweep_down`` (time integration) or ``hbm_one_term`` (the closed form of
model.md section 4, branches 0-2 = smallest to largest root, with slow-flow stability)
or ``hbm_H<n>`` (multi-harmonic continuation with Floquet stability, when asked for).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import Field, model_validator

from fmu_src.model import (
    CableTorque,
    Harmonic,
    PendulumJoint,
    can_stack,
    stack,
    tangent_stiffness,
)

from ..analysis import hbm
from ..analysis.forced import DEFAULT_RESOLUTION
from ..backends.base import Trajectory
from ..study.quantities import Q
from ..study.schema import JointSpec, StateSpec, Strict, StudyBase
from . import TIME_DOMAIN, BatchedKind, CaseResult, Scalars, check_backend, register_kind
from ._build import pendulum
from .forced_response import initial_states

if TYPE_CHECKING:  # the integrators (numba, scipy.integrate) load where a case runs: validate and schema skip them
    from ..analysis.forced.sweep import FrequencySweep


class SweepForcingSpec(Strict):
    """T(t) = amplitude cos(w t + phase); w is the swept frequency."""

    amplitude: Q("N*m", "forcing amplitude")
    phase: Q("rad", "forcing phase") = 0.0


class FrequencyGridSpec(Strict):
    """num equally spaced frequencies from start to stop."""

    start: Q("rad/s", "lowest frequency", gt=0)
    stop: Q("rad/s", "highest frequency", gt=0)
    num: int = Field(ge=3, le=2000)

    @model_validator(mode="after")
    def _order(self):
        if self.stop <= self.start:
            raise ValueError("stop must be above start")
        return self

    def values(self) -> np.ndarray:
        return np.linspace(self.start, self.stop, self.num)


class SweepIntegrationSpec(Strict):
    """Fixed-step RK4 in forcing periods; settling adaptive to settle_tol, capped."""

    steps_per_period: int = Field(64, ge=16, le=4096)
    settle_periods: int = Field(200, ge=1, description="most periods settled at each frequency")
    initial_settle_periods: int = Field(400, ge=1, description="most periods settled at the first frequency")
    settle_tol: float | None = Field(1e-3, gt=0, description="relative distance to the orbit at which settling stops "
                                                            "(null: always settle_periods)")
    check_every: int = Field(5, ge=3, description="periods between convergence checks")
    measure_periods: int = Field(8, ge=1, description="periods measured at each frequency")
    predictor: bool = Field(True, description="move the carried state along the branch by the secant of the last two "
                                              "frequencies (the slow-sweep limit; not across a jump)")
    shoot: bool = Field(True, description="finish transients by Newton shooting where it converges to a stable "
                                          "orbit within 25 % of the state (needs settle_tol)")


class HbmOverlaySpec(Strict):
    """Harmonic-balance curves drawn with the sweep."""

    one_term: bool = Field(True, description="closed-form one-term curve (polynomial torque; gravity as its "
                                             "Taylor cubic)")
    points: int = Field(600, ge=10, le=20000, description="frequencies of the one-term curve")
    harmonics: int = Field(0, ge=0, le=25, description="multi-harmonic continuation with H harmonics (0: none)")


class FrequencySweepStudy(StudyBase):
    """Sweep the forcing frequency up and down through ``frequencies``."""

    kind: Literal["frequency_sweep"]
    model: JointSpec
    forcing: SweepForcingSpec
    frequencies: FrequencyGridSpec
    initial: StateSpec = StateSpec()
    integration: SweepIntegrationSpec = SweepIntegrationSpec()
    hbm: HbmOverlaySpec = HbmOverlaySpec()
    jump_rtol: float = Field(0.05, gt=0, lt=1, description="up and down differing by more than this (relative) "
                                                           "count as two branches")
    bend_rtol: float = Field(0.01, gt=0, lt=1, description="peak frequency off the linear natural frequency by more "
                                                           "than this (relative) and than one frequency step counts "
                                                           "as hardening / softening")
    probes: list[Q("rad/s", "frequency at which both sweeps' amplitudes are reported", gt=0)] = Field(
        default_factory=list, max_length=8)
    jump_resolution: Q("rad/s", "width to which each detected jump is bracketed past the grid (bisection in w, "
                       "state carried)", gt=0) = DEFAULT_RESOLUTION
    refine_jumps: bool = Field(True, description="bracket each jump to jump_resolution (false: the grid's "
                                                 "midpoint only)")


def hysteresis_interval(omega: np.ndarray, up: np.ndarray, down: np.ndarray, rtol: float) -> np.ndarray:
    """Indices where the up and down amplitudes differ by more than rtol of the larger one (or one escaped)."""
    with np.errstate(invalid="ignore"):
        differ = np.abs(up - down) > rtol * np.fmax(np.abs(up), np.abs(down))
    return np.flatnonzero(differ | (np.isfinite(up) != np.isfinite(down)))


def hysteresis_islands(omega: np.ndarray, up: np.ndarray, down: np.ndarray, rtol: float) -> list[np.ndarray]:
    """The multi-valued intervals: runs of consecutive grid indices where the two sweeps differ."""
    idx = hysteresis_interval(omega, up, down, rtol)
    return [run for run in np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1) if run.size]


def jump_indices(omega: np.ndarray, up: np.ndarray, down: np.ndarray, rtol: float,
                 settled: np.ndarray | None = None) -> tuple[tuple[int, int] | None, tuple[int, int] | None]:
    """Grid indices (on, off) of each sweep's jump: the upward sweep's, then the downward sweep's.

    Only settled points count (``settled``: both directions settled at that frequency); a
    point where a sweep hit its period cap is mid-transient and no branch point, so it is
    dropped and the jump lies between the settled neighbours. Both for hardening and
    softening, the upward sweep leaves the multi-valued interval at its upper edge and the
    downward sweep at its lower edge; "on" is the edge's last point on the branch, "off"
    the next settled point past it (None where the interval reaches the grid's end). With
    several intervals (secondary resonances, subharmonic windows) the main one is taken:
    the one where the two sweeps differ most.
    """
    keep = np.flatnonzero(np.ones(omega.size, bool) if settled is None else settled)
    islands = hysteresis_islands(omega[keep], up[keep], down[keep], rtol)
    if not islands:
        return None, None
    u, d = up[keep], down[keep]
    with np.errstate(invalid="ignore"):
        gap = [np.nanmax(np.where(np.isfinite(u[r]) & np.isfinite(d[r]), np.abs(u[r] - d[r]), np.inf))
               for r in islands]
    main = islands[int(np.argmax(gap))]
    hi, lo = main[-1], main[0]
    jump_up = (int(keep[hi]), int(keep[hi + 1])) if hi + 1 < keep.size else None
    jump_down = (int(keep[lo]), int(keep[lo - 1])) if lo > 0 else None
    return jump_up, jump_down


def jump_frequencies(omega: np.ndarray, up: np.ndarray, down: np.ndarray, rtol: float,
                     settled: np.ndarray | None = None) -> tuple[float, float]:
    """(jump of the upward sweep, jump of the downward sweep) [rad/s] on the grid, NaN where none lies inside.

    Each jump is placed midway between the last settled frequency on the branch and the next
    settled one past it (``jump_indices``); ``refine_jump`` reads it finer.
    """
    pair = jump_indices(omega, up, down, rtol, settled)
    return tuple(float(0.5 * (omega[p[0]] + omega[p[1]])) if p else float("nan") for p in pair)


def sweep_scalars(sweep: FrequencySweep, lane: int, rtol: float, s: Scalars) -> None:
    """Manifest scalars of one sweep (lane = flat case index of the batch), into ``s``."""
    def col(a):
        return a.reshape(a.shape[0], -1)[:, lane]

    w = sweep.omega
    up, down = col(sweep.up.amplitude), col(sweep.down.amplitude)
    settled = col(sweep.up.settled) & col(sweep.down.settled)
    j_up, j_down = jump_frequencies(w, up, down, rtol, settled)
    s.put("jump", bool(hysteresis_interval(w[settled], up[settled], down[settled], rtol).size))
    s.put("jump_frequency_up", j_up, "rad/s")
    s.put("jump_frequency_down", j_down, "rad/s")
    s.put("hysteresis_intervals", len(hysteresis_islands(w[settled], up[settled], down[settled], rtol)))
    for name, a in (("up", up), ("down", down)):
        finite = np.isfinite(a)
        k = int(np.nanargmax(a)) if finite.any() else 0
        s.put(f"amplitude_max_{name}", float(a[k]) if finite.any() else float("nan"), "rad")
        s.put(f"frequency_at_max_{name}", float(w[k]) if finite.any() else float("nan"), "rad/s")
        s.put(f"escaped_{name}", int(np.sum(~finite)))
    both = np.concatenate([up, down])
    if np.isfinite(both).any():
        k = int(np.nanargmax(both))
        s.put("amplitude_max", float(both[k]), "rad")
        s.put("peak_frequency", float(np.concatenate([w, w])[k]), "rad/s")
        s.put("peak_inside", bool(0 < k % w.size < w.size - 1))  # a peak on the grid's edge may lie beyond it
    else:
        s.put("amplitude_max", float("nan"), "rad")
        s.put("peak_frequency", float("nan"), "rad/s")
        s.put("peak_inside", False)
    resid = np.concatenate([col(sweep.up.residual), col(sweep.down.residual)])
    s.put("settle_residual_max", float(np.max(resid[np.isfinite(resid)])) if np.isfinite(resid).any() else float("nan"),
          "1")
    # every point (either direction) that hit its period cap without settling, not only non-finite residuals
    s.put("unsettled_points", int(np.sum(~col(sweep.up.settled)) + np.sum(~col(sweep.down.settled))))
    periods = sweep.settle_periods.reshape(sweep.settle_periods.shape[:2] + (-1,))[:, :, lane]
    s.put("settle_periods_total", int(np.sum(np.max(periods, axis=1))))  # up and down step together


def probe_scalars(omega: np.ndarray, up: np.ndarray, down: np.ndarray, probes: list[float], rtol: float,
                  s: Scalars) -> None:
    """Both sweeps' amplitudes at the grid frequency nearest each probe; branches = 2 where they differ."""
    for k, p in enumerate(probes):
        i = int(np.argmin(np.abs(omega - p)))
        pair = np.array([up[i], down[i]])
        differ = hysteresis_interval(omega[i:i + 1], up[i:i + 1], down[i:i + 1], rtol).size > 0
        s.put(f"probe{k}_frequency", float(omega[i]), "rad/s")
        s.put(f"probe{k}_amplitude_up", float(up[i]), "rad")
        s.put(f"probe{k}_amplitude_down", float(down[i]), "rad")
        s.put(f"probe{k}_amplitude_high", float(np.nanmax(pair)), "rad")
        s.put(f"probe{k}_amplitude_low", float(np.nanmin(pair)), "rad")
        s.put(f"probe{k}_branches", 2 if differ else 1)


def bend_scalars(peak: float, natural: float, rtol: float, step: float, s: Scalars, inside: bool = True) -> None:
    """Where the peak lies against the linear natural frequency: hardening bends right, softening left.

    A shift counts only beyond rtol of the natural frequency and beyond one grid step (the
    sampled peak is only known to a step); otherwise the response reads "linear". A peak on
    the edge of the grid is no resonance peak: "no peak in range".
    """
    shift = peak / natural - 1.0 if natural > 0 and np.isfinite(peak) else float("nan")
    limit = max(rtol, step / natural) if natural > 0 else rtol
    bend = "hardening" if shift > limit else ("softening" if shift < -limit else "linear")
    if not inside:
        bend = "no peak in range"
    s.put("linear_natural_frequency", natural, "rad/s")
    s.put("peak_shift", shift, "1")
    s.put("bend", bend if np.isfinite(shift) else "unknown")


FOLD_HARMONICS = 5  # harmonics of the continuation whose folds stand beside the refined jumps (when none is asked)


def refine_jumps(case: "FrequencySweepStudy", joint: PendulumJoint, sweep: FrequencySweep, lane: int,
                 folds: list[float] | None, s: Scalars) -> None:
    """Each detected jump bracketed to ``case.jump_resolution`` (``refine_jump``), with the continuation's fold.

    Scalars per sweep direction d (up: the upward sweep's jump, down: the downward's):
    jump_frequency_d (the bracket's middle; the grid's midpoint stays as jump_frequency_d_grid),
    jump_d_bracket_low / _high, jump_d_fold_mhbm (the nearest fold of the multi-harmonic
    continuation) and jump_d_minus_fold, all in rad/s; jump_d_amplitude_on [rad], the branch's
    amplitude at the bracket's end where it still exists (where the figure's jump arrow starts).
    """
    from ..analysis.forced.jumps import refine_jump

    def col(a):
        return a.reshape(a.shape[0], -1)[:, lane]

    spec, w = case.integration, sweep.omega
    up, down = col(sweep.up.amplitude), col(sweep.down.amplitude)
    settled = col(sweep.up.settled) & col(sweep.down.settled)
    pairs = dict(zip(("up", "down"), jump_indices(w, up, down, case.jump_rtol, settled)))
    s.put("jump_resolution", case.jump_resolution, "rad/s")
    for d, direction in (("up", sweep.up), ("down", sweep.down)):
        amp, pair = col(direction.amplitude), pairs[d]
        s.put(f"jump_frequency_{d}_grid", s.values[f"jump_frequency_{d}"], "rad/s")
        low = high = fold = amp_on = float("nan")
        if pair is not None:
            on, off = pair
            state = direction.final_state.reshape(w.size, 2, -1)[on, :, lane]
            edge = float(w[-1] if off > on else w[0])
            br = refine_jump(joint, state, float(w[on]), float(w[off]), float(amp[on]), float(amp[off]),
                             case.jump_resolution, spec.steps_per_period, limit=edge)
            low, high, amp_on = br.low, br.high, br.amplitude_on
            s.put(f"jump_frequency_{d}", br.middle, "rad/s")
            step = float(w[1] - w[0])
            near = [f for f in folds or [] if abs(f - br.middle) <= 2 * step]  # a fold of this jump, not another
            if near:
                fold = min(near, key=lambda f: abs(f - br.middle))
        s.put(f"jump_{d}_bracket_low", low, "rad/s")
        s.put(f"jump_{d}_bracket_high", high, "rad/s")
        s.put(f"jump_{d}_fold_mhbm", fold, "rad/s")
        s.put(f"jump_{d}_amplitude_on", amp_on, "rad")  # the branch's amplitude where it was last found
        s.put(f"jump_{d}_minus_fold", 0.5 * (low + high) - fold, "rad/s")


def _rows(curve: str, branch: np.ndarray | int, omega, amplitude, first, phase, stable) -> dict[str, np.ndarray]:
    n = np.size(omega)
    return {"curve": np.full(n, curve, dtype=object), "branch": np.broadcast_to(branch, n).astype(int),
            "forcing_frequency": np.asarray(omega, float), "amplitude": np.asarray(amplitude, float),
            "first_harmonic": np.asarray(first, float), "phase": np.asarray(phase, float),
            "stable": np.asarray(stable, bool)}


def one_term_rows(joint: PendulumJoint, omegas: np.ndarray) -> tuple[dict[str, np.ndarray], list[hbm.Fold]]:
    """The one-term curve (all roots, slow-flow stability) and its folds."""
    co = hbm.duffing_coefficients(joint)
    fr = hbm.frequency_response(co, omegas)
    keep = np.isfinite(fr.amplitude)
    branch = np.broadcast_to(np.arange(3), fr.amplitude.shape)
    w = np.broadcast_to(omegas[:, None], fr.amplitude.shape)
    return (_rows("hbm_one_term", branch[keep], w[keep], fr.amplitude[keep], fr.amplitude[keep], fr.phase[keep],
                  fr.stable[keep]), hbm.fold_points(co))


def multi_harmonic_branch(joint: PendulumJoint, lo: float, hi: float, harmonics: int, s: Scalars,
                          stability: bool = True):
    """The continued branch, or None; a failure never discards the finished time-domain sweep.

    Frequencies where Newton failed and the continuation restarted past them are reported as
    hbm_gaps (count), hbm_gap_first and hbm_gap_restart (where it took the branch up again, rad/s),
    with hbm_harmonics (H); a continuation that failed as a whole leaves
    hbm_error (its message; empty otherwise) and no curve.
    """
    from ..analysis import mhbm

    try:
        br = mhbm.continue_branch(joint, lo, hi, harmonics=harmonics, stability=stability, max_amplitude=50.0)
    except (RuntimeError, ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
        continuation_scalars(s, harmonics, 1, lo, float("nan"), f"H = {harmonics} continuation failed: {str(exc)[:200]}")
        return None
    continuation_scalars(s, harmonics, len(br.gaps), br.gaps[0] if br.gaps else float("nan"),
                         br.restarts[0] if br.restarts else float("nan"))
    return br


def continuation_scalars(s: Scalars, harmonics: int = 0, gaps: int = 0, first: float = float("nan"),
                         restart: float = float("nan"), error: str = "") -> None:
    """The continuation's scalars, the same set for every case (no continuation: H = 0, no gaps), so that a
    study's manifest has the same columns in the same order whichever case comes first."""
    s.put("hbm_gaps", gaps)
    s.put("hbm_gap_first", first, "rad/s")
    s.put("hbm_gap_restart", restart, "rad/s")
    s.put("hbm_harmonics", harmonics)
    s.put("hbm_error", error)


def multi_harmonic_rows(br, harmonics: int) -> dict[str, np.ndarray]:
    return _rows(f"hbm_H{harmonics}", 0, br.omega, br.amplitude, br.first_harmonic, br.phase, br.stable)


def _concat(parts: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


@register_kind
class FrequencySweepKind(BatchedKind):
    name = "frequency_sweep"
    Study = FrequencySweepStudy
    backends = TIME_DOMAIN  # its own batched RK4 in forcing phase, or the FMU's (settled without shooting)

    def run_batch(self, cases: list[FrequencySweepStudy], backend: str | None = None) -> list[CaseResult | Exception]:
        """Sweeps on one frequency grid with one integration setting advance together."""
        from ..analysis.forced import fmu_periods
        from ..analysis.forced.period_lanes import engine_for
        from ..analysis.forced.sweep import frequency_sweep

        check_backend(self, backend)
        joints = [_joint(c) for c in cases]
        same = {(c.frequencies, c.integration) for c in cases}
        if len(cases) > 1 and (len(same) != 1 or not can_stack(joints)):
            return self.run_each(cases, backend)
        spec, grid = cases[0].integration, cases[0].frequencies.values()
        sweep = frequency_sweep(stack(joints) if len(joints) > 1 else joints[0], grid, spec.settle_periods,
                                spec.measure_periods, spec.steps_per_period, y0=initial_states(cases),
                                initial_settle_periods=spec.initial_settle_periods, settle_tol=spec.settle_tol,
                                check_every=spec.check_every, shoot=spec.shoot, predictor=spec.predictor,
                                engine=engine_for(backend))
        out: list[CaseResult | Exception] = []
        for lane, (case, joint) in enumerate(zip(cases, joints)):
            try:
                result = self._result(case, joint, sweep, lane)
                if fmu_periods.is_fmu(backend) and spec.shoot:
                    result.scalars["shoot_note"] = fmu_periods.SHOOT_NOTE
                if fmu_periods.is_fmu(backend) and case.refine_jumps:
                    result.scalars["jump_refinement_note"] = fmu_periods.JUMP_NOTE
                out.append(result)
            except Exception as exc:
                out.append(exc)
        return out

    def _result(self, case: FrequencySweepStudy, joint: PendulumJoint, sweep: FrequencySweep, lane: int) -> CaseResult:
        def col(a):
            return a.reshape(a.shape[0], -1)[:, lane]

        w = sweep.omega
        parts = [_rows(f"sweep_{d}", 0, w, col(getattr(sweep, d).amplitude), col(getattr(sweep, d).first_harmonic),
                       col(getattr(sweep, d).phase), np.isfinite(col(getattr(sweep, d).amplitude)))
                 for d in ("up", "down")]
        s = Scalars()
        sweep_scalars(sweep, lane, case.jump_rtol, s)
        up, down = col(sweep.up.amplitude), col(sweep.down.amplitude)
        probe_scalars(w, up, down, case.probes, case.jump_rtol, s)
        natural = _linear_natural_frequency(joint)
        bend_scalars(s.values["peak_frequency"], natural, case.bend_rtol, float(w[1] - w[0]), s,
                     s.values["peak_inside"])
        if case.hbm.one_term and not isinstance(joint.torque, CableTorque):
            rows, folds = one_term_rows(joint, np.linspace(w[0], w[-1], case.hbm.points))
            parts.append(rows)
            inside = [f.omega for f in folds]
            s.put("hbm_fold_count", len(inside))
            s.put("hbm_fold_low", min(inside) if inside else float("nan"), "rad/s")
            s.put("hbm_fold_high", max(inside) if inside else float("nan"), "rad/s")
        branch = None
        if case.hbm.harmonics:
            branch = multi_harmonic_branch(joint, float(w[0]), float(w[-1]), case.hbm.harmonics, s)
            if branch is not None:
                parts.append(multi_harmonic_rows(branch, case.hbm.harmonics))
        if case.refine_jumps:
            if branch is None and s.values["jump"] and not case.hbm.harmonics:  # folds beside the refined jumps
                branch = multi_harmonic_branch(joint, float(w[0]), float(w[-1]), FOLD_HARMONICS, s,
                                               stability=False)  # its gaps are the folds' caveat: recorded
            elif not case.hbm.harmonics:
                continuation_scalars(s)
            refine_jumps(case, joint, sweep, lane, None if branch is None else [f.omega for f in branch.folds], s)
        table = _concat(parts)
        table["curve"] = table["curve"].astype(str)
        table_units = {"forcing_frequency": "rad/s", "amplitude": "rad", "first_harmonic": "rad", "phase": "rad"}
        return CaseResult.of(Trajectory(time=None, columns=table, units=table_units), s)

def _linear_natural_frequency(joint: PendulumJoint) -> float:
    """sqrt((tau'(0) + G'(0)) / I): the small-amplitude natural frequency (any torque law)."""
    k = float(tangent_stiffness(joint, np.array(0.0)))
    return float(np.sqrt(k)) if k > 0 else float("nan")


def _joint(case: FrequencySweepStudy) -> PendulumJoint:
    """The joint with the sweep's forcing amplitude; the frequency is set by the sweep."""
    joint = pendulum(case.model)
    return PendulumJoint(joint.inertia, joint.damping, joint.torque, joint.gravity,
                         Harmonic(case.forcing.amplitude, 1.0, case.forcing.phase))
