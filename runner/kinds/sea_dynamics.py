"""Series elastic actuator driven by a motor torque (thesis Ch. 6.3, Figs. 6.3-6.6).

Two forms, chosen by ``form`` and stated in every study file:

- ``two_inertia``: the full model of model.md 3.3 (motor inertia I_m, pendulum I_p, the
  joint between them, gravity selectable), states theta, omega, theta_motor, omega_motor;
- ``error_equation``: Eq. 6.6, I_m I_p e'' + B (I_m + I_p) e' + (I_m + I_p) tau(e) = I_p T_m(t),
  for e = theta_m - theta_p; it holds only without gravity, so gravity must be off.

Motor torque: harmonic T_m cos(w t), constant T_m, or zero (the three curves of Fig. 6.3).

``analysis: time_series`` integrates from ``initial`` and stores error and error rate (the
phase plane of Fig. 6.6). ``analysis: frequency_response`` (error equation only) uses
that Eq. 6.6 divided by I_m + I_p is a driven Duffing oscillator,
I_eff e'' + B e' + tau(e) = (I_p / (I_m + I_p)) T_m cos(w t) with I_eff = I_m I_p / (I_m + I_p),
and evaluates its one-term harmonic balance (runner.analysis.hbm) on a frequency grid;
``integrate: true`` adds a time-integrated sweep up and down (runner.analysis.forced.sweep)
as an independent check of the curve and of jumps.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from fmu_src.model import Harmonic, PendulumJoint, PolynomialTorque

from ..analysis import hbm
from ..analysis.sampled import refined_extreme, refined_max_abs
from ..backends import Trajectory, get_backend
from ..study.quantities import Q
from ..study.schema import SimulationSpec, Strict, StudyBase
from . import NATIVE, CaseResult, Kind, register_kind
from ._actuator import ActuatorSpec, error_equation, series_elastic
from ._build import grid_and_options, torque_law


class MotorTorqueSpec(Strict):
    """T_m(t): ``harmonic`` amplitude*cos(frequency*t), ``constant`` amplitude, or ``zero``."""

    type: Literal["harmonic", "constant", "zero"] = "harmonic"
    amplitude: Q("N*m", "motor torque T_m") = 0.0
    frequency: Q("rad/s", "angular frequency (harmonic only)", ge=0) = 0.0

    def harmonic(self) -> Harmonic:
        if self.type == "harmonic":
            return Harmonic(self.amplitude, self.frequency)
        if self.type == "constant":
            return Harmonic(offset=self.amplitude)
        return Harmonic()


class SeaInitialSpec(Strict):
    """Initial error e = theta_m - theta_p and its rate; the pendulum's state for the two-inertia form."""

    error: Q("rad", "initial e") = 0.0
    error_rate: Q("rad/s", "initial e'") = 0.0
    theta: Q("rad", "initial pendulum angle (two_inertia)") = 0.0
    omega: Q("rad/s", "initial pendulum velocity (two_inertia)") = 0.0


class SeaFrequencyGridSpec(Strict):
    """Frequencies of the response curve, and the optional time-integrated check."""

    start: Q("rad/s", "lowest frequency", gt=0)
    stop: Q("rad/s", "highest frequency", gt=0)
    num: int = Field(200, ge=2, le=5000)
    spacing: Literal["linear", "log"] = "linear"
    integrate: bool = Field(False, description="also sweep up and down by RK4 time integration (slower)")
    integrate_points: int = Field(16, ge=2, le=500,
                                  description="frequencies of the RK4 sweep (evenly picked from the grid)")
    settle_periods: int = Field(15, ge=1)
    measure_periods: int = Field(3, ge=1)
    steps_per_period: int = Field(48, ge=16, description="RK4 steps per forcing period "
                                  "(stable for omega >~ 2 pi |lambda| / (2.8 steps), lambda the fastest mode)")

    def omegas(self) -> np.ndarray:
        if self.spacing == "log":
            return np.geomspace(self.start, self.stop, self.num)
        return np.linspace(self.start, self.stop, self.num)


class SeaDynamicsStudy(StudyBase):
    kind: Literal["sea_dynamics"]
    form: Literal["two_inertia", "error_equation"]
    analysis: Literal["time_series", "frequency_response"] = "time_series"
    actuator: ActuatorSpec
    motor_torque: MotorTorqueSpec = MotorTorqueSpec()
    initial: SeaInitialSpec = SeaInitialSpec()
    simulation: SimulationSpec | None = None
    frequency_response: SeaFrequencyGridSpec | None = None

    @model_validator(mode="after")
    def _sections(self):
        if self.form == "error_equation" and self.actuator.gravity.mode != "off":
            raise ValueError("form error_equation (Eq. 6.6) neglects gravity: set actuator.gravity.mode: off "
                             "or use form: two_inertia")
        if self.analysis == "time_series" and self.simulation is None:
            raise ValueError("analysis time_series needs a simulation section")
        if self.analysis == "frequency_response":
            if self.frequency_response is None:
                raise ValueError("analysis frequency_response needs a frequency_response section")
            if self.form != "error_equation":
                raise ValueError("frequency_response is computed for form error_equation only")
            if self.frequency_response.stop <= self.frequency_response.start:
                raise ValueError("frequency_response.stop must exceed start")
        return self


def equivalent_oscillator(spec: ActuatorSpec, amplitude: float) -> PendulumJoint:
    """Eq. 6.6 over (I_m + I_p): the single-inertia Duffing oscillator with the same e(t)."""
    im, ip = spec.motor_inertia, spec.inertia
    return PendulumJoint(im * ip / (im + ip), spec.damping, torque_law(spec.torque),
                         forcing=Harmonic(amplitude * ip / (im + ip)))


def _error_summary(t: np.ndarray, e: np.ndarray, de: np.ndarray, period: float | None) -> tuple[dict, dict]:
    """Extremes of e, its final value, and its mean and half peak-to-peak over the last period (or last 10 %).

    error_max and error_min are read between the samples: the cubic Hermite through
    (e, e') on the two intervals beside the extreme sample, its stationary point
    (runner.analysis.sampled.refined_extreme). At a 2 ms output the largest sample misses
    the start overshoot by ~3e-3 rad; the cubic is fourth-order in the output interval.
    """
    span = period if period and period < (t[-1] - t[0]) / 2 else 0.1 * (t[-1] - t[0])
    tail = e[t >= t[-1] - span]
    amplitude = 0.5 * float(tail.max() - tail.min())
    oscillates = amplitude > 1e-9 * float(np.max(np.abs(e)))  # else the ratio is rounding noise
    scalars = {"error_max": refined_extreme(t, e, de)[0], "error_min": refined_extreme(t, e, de, largest=False)[0], "error_final": float(e[-1]),
               "error_mean_tail": float(tail.mean()), "error_amplitude_tail": amplitude,
               "error_mean_over_amplitude": float(tail.mean()) / amplitude if oscillates else float("nan")}
    units = {k: "rad" for k in scalars}
    units["error_mean_over_amplitude"] = "1"
    return scalars, units


def _escape_amplitude(law: PolynomialTorque) -> float:
    """Largest bounded amplitude: the potential barrier sqrt(a/|y|) of a softening cubic (inf otherwise).

    Past it the motion is not bounded; the one-term balance still returns large-amplitude
    roots there (at every frequency), which are artefacts and are left out.
    """
    a, y = float(law.a), float(law.y)
    return float(np.sqrt(a / -y)) if y < 0 < a else float("inf")


@register_kind
class SeaDynamics(Kind):
    name = "sea_dynamics"
    Study = SeaDynamicsStudy
    backends = NATIVE

    def run_case(self, case: SeaDynamicsStudy, backend: str | None = None) -> CaseResult:
        if case.analysis == "frequency_response":
            return self._frequency_response(case)
        return self._time_series(case, backend)

    # -- time series ----------------------------------------------------------------------
    def _time_series(self, case: SeaDynamicsStudy, backend: str | None) -> CaseResult:
        from ..analysis.power import invert_torque

        name = backend or case.simulation.backend
        if name != "native":
            raise ValueError(f"sea_dynamics runs on the native backend only; got {name!r}")
        drive, ini = case.motor_torque.harmonic(), case.initial
        if case.form == "error_equation":
            system = error_equation(case.actuator, drive)
            y0 = np.array([ini.error, ini.error_rate])
        else:
            system = series_elastic(case.actuator, drive)
            y0 = np.array([ini.theta, ini.omega, ini.theta + ini.error, ini.omega + ini.error_rate])
        grid, options = grid_and_options(case.simulation)
        traj = get_backend(name).simulate(system, y0, grid, options)
        if case.form == "two_inertia":
            traj.columns["error_rate"] = traj["omega_motor"] - traj["omega"]
            traj.units["error_rate"] = "rad/s"
        traj.columns["motor_torque"] = np.broadcast_to(drive.value(traj.time), traj.time.shape).astype(float)
        traj.units["motor_torque"] = "N*m"
        mt = case.motor_torque
        period = 2 * np.pi / mt.frequency if mt.type == "harmonic" and mt.frequency > 0 else None
        scalars, units = _error_summary(traj.time, traj["error"], traj["error_rate"], period)
        if case.form == "two_inertia":  # |x| extremes, refined like the error's
            scalars["theta_max_abs"] = refined_max_abs(traj.time, traj["theta"], traj["omega"])
            scalars["theta_motor_max_abs"] = refined_max_abs(traj.time, traj["theta_motor"], traj["omega_motor"])
            units.update(theta_max_abs="rad", theta_motor_max_abs="rad")
        if mt.type != "harmonic" and case.actuator.gravity.mode == "off":
            # static error of a constant torque: (I_m + I_p) tau(e) = I_p T_m on both forms
            im, ip = case.actuator.motor_inertia, case.actuator.inertia
            target = np.array([mt.amplitude * ip / (im + ip) if mt.type == "constant" else 0.0])
            scalars["error_static"] = float(invert_torque(torque_law(case.actuator.torque), target)[0])
            units["error_static"] = "rad"
        return CaseResult(traj, scalars, units)

    # -- frequency response ---------------------------------------------------------------
    def _frequency_response(self, case: SeaDynamicsStudy) -> CaseResult:
        from ..analysis.forced.sweep import frequency_sweep

        if case.motor_torque.type != "harmonic":
            raise ValueError("frequency_response needs motor_torque.type: harmonic (its frequency is the swept one)")
        grid = case.frequency_response
        joint = equivalent_oscillator(case.actuator, case.motor_torque.amplitude)
        if not isinstance(joint.torque, PolynomialTorque):
            raise ValueError("the one-term harmonic balance needs a polynomial torque law (fit the cable law first)")
        co = hbm.duffing_coefficients(joint)
        omegas = grid.omegas()
        fr = hbm.frequency_response(co, omegas)
        bounded = np.isfinite(fr.amplitude) & (fr.amplitude < _escape_amplitude(joint.torque))
        amp = np.where(bounded, fr.amplitude, np.nan)
        stable = fr.stable & bounded
        cols = {"forcing_frequency": omegas}
        units = {"forcing_frequency": "rad/s"}
        for i in range(3):
            cols[f"amplitude_{i + 1}"], cols[f"stable_{i + 1}"] = amp[:, i], stable[:, i]
            units[f"amplitude_{i + 1}"] = "rad"
        largest = np.nanmax(np.where(stable, amp, np.nan), axis=1)
        peak = int(np.nanargmax(largest))
        multivalued = int(np.sum(np.sum(bounded, axis=1) > 1))
        scalars = {"peak_amplitude": float(largest[peak]), "peak_frequency": float(omegas[peak]),
                   "natural_frequency": co.natural_frequency, "has_jump": multivalued > 0,
                   "multivalued_frequencies": multivalued}
        sunits = {"peak_amplitude": "rad", "peak_frequency": "rad/s", "natural_frequency": "rad/s",
                  "multivalued_frequencies": "1"}
        if grid.integrate:
            picked = omegas[np.unique(np.linspace(0, omegas.size - 1, grid.integrate_points).round().astype(int))]
            sweep = frequency_sweep(joint, picked, settle_periods=grid.settle_periods,
                                    measure_periods=grid.measure_periods, steps_per_period=grid.steps_per_period)
            up, down = sweep.up.amplitude, sweep.down.amplitude
            if not (np.all(np.isfinite(up)) and np.all(np.isfinite(down))):
                raise ValueError("the RK4 frequency sweep went unstable: "
                                 "raise frequency_response.start or steps_per_period")
            on_grid = np.searchsorted(omegas, picked)
            for name, values in (("amplitude_sweep_up", up), ("amplitude_sweep_down", down)):
                cols[name] = np.full(omegas.size, np.nan)
                cols[name][on_grid] = values
                units[name] = "rad"
            scalars["sweep_jump"] = bool(np.max(np.abs(up - down)) > 0.05 * np.max(up))
            scalars["sweep_peak_amplitude"] = float(np.max(up))
            scalars["sweep_peak_frequency"] = float(picked[int(np.argmax(up))])
            sunits.update(sweep_peak_amplitude="rad", sweep_peak_frequency="rad/s")
        return CaseResult(Trajectory(None, cols, units), scalars, sunits)
