"""Harmonic balance against time integration of the same forced case (thesis Ch. 5.3 and beyond).

One forcing case I th'' + B th' + G(th) + tau(th) = T cos(w t): the integration runs whole
forcing periods until the stroboscopic points repeat (the transient's end, detected to a
stated tolerance, or a stated number of periods), then the last periods are measured. Against
that steady state stand

- the one-term solution A cos(w t - phi) of model.md section 4 (closed form; the cubic torque
  with gravity in its Taylor form, as the thesis's balance); where it has three solutions, the
  one nearest to the integration's first harmonic (as a complex amplitude, so the phase
  tells the resonant branch from the unstable middle one);
- the H-harmonic balance of the true law (exact sin of gravity, any torque law), solved by
  Newton from the integration's own Fourier coefficients, with its Floquet stability.

Thesis Ch. 5.3 took w and A at the one-term curve's maximum (``frequency_at: peak``), started
the integration at theta = A, theta' = 0 (``start: one_term_amplitude``) and compared it with
A cos(w t), dropping the phase: that comparison over the first periods is reported too
(``thesis_style_max_error``), labelled as such.

The integration is DOP853 (scipy, per case, tight tolerances) or the model core's compiled
RK4 (``method: rk4``, ``substeps`` steps per stored sample), some hundred times faster over the
long transients of a lightly damped joint. RK4's error is measured, not assumed: its
steady orbit is closed by Newton on the period map at the step h and at h/2 (each map's own
fixed point, so no transient is left in the difference), and Richardson's estimate
16/15 |theta_h - theta_h/2| plus the measured periods' distance from the h-orbit is recorded as
``integration_error`` (rad), a bound on the measured steady state's error to compare with the
claims' tolerances.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Literal

import numpy as np
from pydantic import Field

from fmu_src.model import PolynomialTorque

from ..analysis import hbm
from ..backends import Trajectory
from ..study.schema import HarmonicSpec, JointSpec, StateSpec, Strict, StudyBase
from . import NATIVE, CaseResult, Kind, Scalars, register_kind
from ._build import pendulum


class IntegrationSpec(Strict):
    """How the reference integration runs and when its transient counts as over."""

    method: Literal["dop853", "rk4"] = "dop853"
    substeps: int = Field(1, ge=1, le=64, description="rk4: RK4 steps per stored sample (h = 2 pi / "
                                                        "(steps_per_period * substeps) in forcing phase)")
    rtol: float = Field(1e-11, gt=0, lt=1)
    atol: float = Field(1e-12, gt=0)
    steps_per_period: int = Field(256, ge=16, le=8192, description="samples (RK4 steps) per forcing period")
    transient_periods: int | None = Field(None, ge=0, description="periods discarded; None: detect the end")
    settle_tol: float = Field(1e-8, gt=0, description="strobe points repeat to this fraction of the range")
    max_periods: int = Field(2000, ge=2, le=200000, description="give up detecting after this many periods")
    measure_periods: int = Field(5, ge=1, le=1000)
    chunk_periods: int = Field(50, ge=1, le=10000, description="periods integrated between transient checks")


class HbmVsTimeStudy(StudyBase):
    """One forcing case: HBM (one-term and H-term) against the integration after its transient."""

    kind: Literal["hbm_vs_time"]
    model: JointSpec
    forcing: HarmonicSpec
    frequency_at: Literal["given", "peak"] = Field(
        "given", description="peak: drive at the one-term curve's maximum (thesis Ch. 5.3), ignoring forcing.frequency")
    start: Literal["given", "one_term_state", "one_term_amplitude"] = Field(
        "given", description="given: ``initial``; one_term_state: on the (largest) one-term solution; "
                             "one_term_amplitude: theta = A, theta' = 0 (the thesis's choice)")
    initial: StateSpec = StateSpec()
    harmonics: int = Field(9, ge=1, le=64)
    integration: IntegrationSpec = IntegrationSpec()
    thesis_window_periods: int = Field(5, ge=1, le=1000,
                                       description="periods from t = 0 of the thesis-style comparison with A cos(w t)")


def _one_term(co: hbm.DuffingCoefficients | None, omega: float) -> tuple[np.ndarray, np.ndarray]:
    if co is None:
        return np.array([]), np.array([])
    amps = hbm.amplitudes(co, omega)
    return amps, hbm.phase(co, omega, amps)


def _period_map(joint, states: np.ndarray, steps: int, every: int) -> np.ndarray:
    """One forcing period from each column of ``states`` (2, n) by the compiled RK4 (``steps`` steps),
    sampled every ``every`` steps: shape (steps // every + 1, 2, n)."""
    from ..analysis.forced.phase_integration import integrate_periods

    return integrate_periods(joint, states, 1, steps, sample_every=every, method="rk4").y


def rk4_orbit(joint, state: np.ndarray, steps: int, max_iter: int = 12) -> np.ndarray | None:
    """The fixed point of the RK4 period map (``steps`` steps per period) next to ``state``, or None.

    Newton with the map's Jacobian by central differences: the five states (base, +-d theta,
    +-d omega) are lanes of one compiled batch, so an iteration costs one period of five lanes.
    Converged when the map moves the point by at most 1e-12 of its size (rounding over a period)."""
    p = np.asarray(state, dtype=float).copy()
    size = max(float(np.hypot(*p)), 1e-12)
    d = 1e-5 * size
    probes = np.array([[0, 0], [d, 0], [-d, 0], [0, d], [0, -d]]).T
    for _ in range(max_iter):
        end = _period_map(joint, p[:, None] + probes, steps, steps)[-1]
        f = end[:, 0] - p
        if not np.all(np.isfinite(end)):
            return None
        if np.linalg.norm(f) <= 1e-12 * size:
            return p
        jac = np.stack([(end[:, 1] - end[:, 2]) / (2 * d), (end[:, 3] - end[:, 4]) / (2 * d)], axis=1) - np.eye(2)
        p = p - np.linalg.solve(jac, f)
    return None


def rk4_error_bound(joint, measured: np.ndarray, spp: int, substeps: int) -> float:
    """A bound on the error of theta in ``measured`` (whole periods from phase 0, spp samples each, RK4 of
    spp * substeps steps per period): Richardson's 16/15 |theta_h - theta_h/2| between the orbits of the
    RK4 maps at h and h/2, plus the largest distance of the measured samples from the h-orbit.
    inf when an orbit cannot be closed (not settled, escaped or chaotic)."""
    steps = spp * substeps
    orbit_h = rk4_orbit(joint, measured[0], steps)
    orbit_h2 = None if orbit_h is None else rk4_orbit(joint, orbit_h, 2 * steps)
    if orbit_h2 is None:
        return float("inf")
    theta_h = _period_map(joint, orbit_h[:, None], steps, substeps)[:, 0, 0]
    theta_h2 = _period_map(joint, orbit_h2[:, None], 2 * steps, 2 * substeps)[:, 0, 0]
    richardson = 16.0 / 15.0 * float(np.max(np.abs(theta_h - theta_h2)))
    periods = (len(measured) - 1) // spp
    tail = measured[: periods * spp, 0].reshape(periods, spp)
    remainder = float(np.max(np.abs(tail - theta_h[:-1])))
    return richardson + remainder


def _stored_samples(n: int, start: int, spp: int, max_transient: int = 40000) -> np.ndarray:
    """Indices kept in the case file: the transient thinned towards ``max_transient`` samples (but
    never below 16 per period, so the plotted envelope stays true), the measured periods whole."""
    every = max(1, min(int(np.ceil(start / max_transient)), spp // 16))
    return np.concatenate([np.arange(0, start, every), np.arange(start, n)])


@register_kind
class HbmVsTime(Kind):
    name = "hbm_vs_time"
    Study = HbmVsTimeStudy
    backends = NATIVE

    def run_case(self, case: HbmVsTimeStudy, backend: str | None = None) -> CaseResult:
        from ..analysis import mhbm
        from ..analysis.forced.measures import half_peak_to_peak, measure_trajectory
        from ..analysis.forced.phase_integration import TWO_PI, PhaseTrajectory
        from ..analysis.forced.settling import integrate_until_repeating

        joint = pendulum(case.model, case.forcing)
        if float(joint.forcing.phase) != 0.0:
            raise ValueError("hbm_vs_time measures phases against cos(w t): give forcing.phase = 0")
        co = hbm.duffing_coefficients(joint) if isinstance(joint.torque, PolynomialTorque) else None
        s = Scalars()
        if co is not None and co.B0 > 0:
            try:
                peak = hbm.peak_response(co)
                s.put("peak_frequency_hbm1", peak.omega, "rad/s")
                s.put("peak_amplitude_hbm1", peak.amplitude, "rad")
            except ValueError:
                peak = None
        else:
            peak = None
        if case.frequency_at == "peak":
            if peak is None:
                raise ValueError("frequency_at: peak needs a damped polynomial joint whose one-term curve has a peak")
            omega = peak.omega
        else:
            omega = float(joint.forcing.frequency)
            if omega <= 0:
                raise ValueError("forcing.frequency must be > 0 (or use frequency_at: peak)")
        joint = replace(joint, forcing=replace(joint.forcing, frequency=omega))
        amps1, phases1 = _one_term(co, omega)

        if case.start == "given":
            y0 = np.array([case.initial.theta, case.initial.omega])
        else:
            if amps1.size == 0:
                raise ValueError(f"start: {case.start} needs the one-term solution (a polynomial torque)")
            a, ph = amps1[-1], phases1[-1]
            y0 = np.array([a, 0.0]) if case.start == "one_term_amplitude" else np.array(
                [a * np.cos(ph), a * omega * np.sin(ph)])

        spec = case.integration
        spp = spec.steps_per_period
        sub = spec.substeps if spec.method == "rk4" else 1
        tau, y, skip, settled = integrate_until_repeating(
            joint, y0, spp * sub, spec.measure_periods, spec.transient_periods, spec.chunk_periods,
            spec.max_periods, spec.settle_tol, spec.method, spec.rtol, spec.atol)
        tau, y = tau[::sub], y[::sub]  # the stored samples; the stroboscopic points are among them
        n_per = (len(tau) - 1) // spp
        start = (n_per - spec.measure_periods) * spp
        if spec.method == "rk4":
            s.put("integration_error", rk4_error_bound(joint, y[start:], spp, sub), "rad")
        tail = PhaseTrajectory(tau=tau[start:] - tau[start], omega=np.asarray(omega), y=y[start:])
        measured = measure_trajectory(tail, spp)
        amp_t, amp1_t, ph_t = float(measured.amplitude), float(measured.first_harmonic), float(measured.phase)

        hb = mhbm.HarmonicBalance(joint, case.harmonics)
        last = slice(len(tau) - 1 - spp, len(tau) - 1)
        guess = np.linalg.lstsq(hb.basis(tau[last]), y[last, 0], rcond=None)[0]
        z = hb.solve(omega, guess)
        keep = _stored_samples(len(tau), start, spp)  # the samples stored; the measured periods among them
        # the balance's signal only where it is stored or measured: the basis of a whole run (up to ~10^5
        # samples x 23 harmonics' cos and sin) cost a tenth of a case; each row is the same either way
        theta_h = np.full(len(tau), np.nan)
        theta_h[keep] = hb.basis(tau[keep]) @ z
        stable_h = bool(np.max(np.abs(hb.floquet_multipliers(z[None], np.array([omega])))) < 1.0)
        sig = hb.signal(z, 4 * spp)  # one period, endpoint excluded: close it to measure it as a circle
        amp_h = float(half_peak_to_peak(np.append(sig, sig[:1]), periodic=True))  # the integration's measure

        t = tau / omega
        columns = {"theta": y[:, 0], "omega": y[:, 1], "theta_hbm": theta_h, "error_hbm": y[:, 0] - theta_h}
        units = {k: "rad" for k in columns}
        units["omega"] = "rad/s"
        if amps1.size:
            # the one-term solution nearest to the integration's first harmonic A e^{-i phi}
            i1 = int(np.argmin(np.abs(amps1 * np.exp(-1j * phases1) - amp1_t * np.exp(-1j * ph_t))))
            a1, ph1 = float(amps1[i1]), float(phases1[i1])
            theta_1 = a1 * np.cos(tau - ph1)
            columns.update(theta_hbm1=theta_1, error_hbm1=y[:, 0] - theta_1)
            units.update(theta_hbm1="rad", error_hbm1="rad")
            a_thesis = float(amps1[-1])
            window = tau <= TWO_PI * case.thesis_window_periods * (1 + 1e-12)
            theta_thesis = a_thesis * np.cos(tau)
            columns["theta_thesis_style"] = theta_thesis
            units["theta_thesis_style"] = "rad"
            s.put("amplitude_hbm1", a1, "rad")
            s.put("phase_hbm1", ph1, "rad")
            s.put("n_solutions_hbm1", int(amps1.size))
            s.put("rel_diff_hbm1", a1 / amp_t - 1.0, "1")
            s.put("max_error_hbm1", float(np.max(np.abs(columns["error_hbm1"][start:]))), "rad")
            s.put("thesis_style_max_error", float(np.max(np.abs(y[window, 0] - theta_thesis[window]))), "rad")
        s.put("forcing_frequency", omega, "rad/s")
        s.put("amplitude_time", amp_t, "rad")
        s.put("first_harmonic_time", amp1_t, "rad")
        s.put("phase_time", ph_t, "rad")
        s.put("mean_time", float(measured.mean), "rad")
        s.put("amplitude_hbm", amp_h, "rad")
        s.put("first_harmonic_hbm", float(np.hypot(z[1], z[2])), "rad")
        s.put("phase_hbm", float(np.arctan2(z[2], z[1])), "rad")
        s.put("stable_hbm", stable_h)
        s.put("rel_diff_hbm", amp_h / amp_t - 1.0, "1")
        s.put("max_error_hbm", float(np.max(np.abs(columns["error_hbm"][start:]))), "rad")
        s.put("transient_periods", int(skip))
        s.put("transient_time", float(skip * TWO_PI / omega), "s")
        s.put("settled", bool(settled))
        s.put("measure_start_time", float(t[start]), "s")
        return CaseResult.of(Trajectory(t[keep], {k: v[keep] for k, v in columns.items()}, units), s)
