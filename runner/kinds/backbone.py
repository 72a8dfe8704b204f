"""The backbone curve: frequency of the free, undamped oscillation against its amplitude (thesis Fig. 3.1).

Three curves per case, so that each approximation is judged against an exact reference:

- one-term closed form w^2 = c + (3/4) h A^2 (model.md section 4, thesis Eq. 3.5); only for a
  polynomial torque, with gravity in its Taylor cubic as in the thesis;
- multi-harmonic balance with H harmonics of the true restoring law (exact sin of gravity,
  cable law), by continuation in the amplitude (``runner.analysis.mhbm.backbone_branch``);
- the exact frequency from the energy integral (``runner.analysis.mhbm.free_frequency``).

The multi-harmonic backbone is computed by harmonic balance of the unforced undamped
equation (not by time integration of a decaying free response): it is defined for every
amplitude, needs no damping to be "slow", and has the energy integral as an independent check.
Damping in the study's model is ignored (the backbone is the undamped family) and said so.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from fmu_src.model import PolynomialTorque, tangent_stiffness

from ..analysis import hbm
from ..backends import Trajectory
from ..study.quantities import Q
from ..study.schema import JointSpec, Strict, StudyBase
from . import NATIVE, CaseResult, Kind, Scalars, register_kind
from ._build import pendulum


class AmplitudeRange(Strict):
    """Peak amplitudes (turning points) of the free oscillation, evenly spaced."""

    max: Q("rad", "largest peak amplitude", gt=0)
    min: Q("rad", "smallest peak amplitude; 0 means max/num", ge=0) = 0.0
    num: int = Field(60, ge=2, le=2000)

    @model_validator(mode="after")
    def _order(self):
        if self.min >= self.max:
            raise ValueError("amplitude.min must be below amplitude.max")
        return self

    def values(self) -> np.ndarray:
        return np.linspace(self.min or self.max / self.num, self.max, self.num)


class BackboneStudy(StudyBase):
    """Backbone of ``model`` (damping ignored) over ``amplitude``, with ``harmonics`` harmonics."""

    kind: Literal["backbone"]
    model: JointSpec
    amplitude: AmplitudeRange
    harmonics: int = Field(9, ge=1, le=64, description="harmonics of the multi-harmonic balance")


def _one_term(joint, peaks: np.ndarray) -> np.ndarray:
    """The closed form where it is defined (polynomial torque), else NaN."""
    if not isinstance(joint.torque, PolynomialTorque):
        return np.full(peaks.shape, np.nan)
    return hbm.backbone(hbm.duffing_coefficients(joint), peaks)


def _character(omega_linear: float, omega_end: float) -> str:
    if abs(omega_end / omega_linear - 1.0) <= 1e-9:
        return "linear"
    return "hardening" if omega_end > omega_linear else "softening"


@register_kind
class Backbone(Kind):
    name = "backbone"
    Study = BackboneStudy
    backends = NATIVE

    def run_case(self, case: BackboneStudy, backend: str | None = None) -> CaseResult:
        from ..analysis import mhbm

        joint = pendulum(case.model)
        peaks = case.amplitude.values()
        exact = mhbm.free_frequency(joint, peaks)
        if np.any(~np.isfinite(exact)):
            first = float(peaks[np.argmax(~np.isfinite(exact))])
            raise ValueError(f"no free oscillation returns from {first:.4g} rad (beyond the softening barrier); "
                             "lower amplitude.max")
        branch = mhbm.backbone_branch(joint, peaks, case.harmonics)
        one = _one_term(joint, peaks)
        err_one, err_h = one / exact - 1.0, branch.omega / exact - 1.0
        columns = {"peak": peaks, "amplitude_hbm": branch.amplitude, "first_harmonic_hbm": branch.first_harmonic,
                   "frequency_one_term": one, "frequency_hbm": branch.omega, "frequency_exact": exact,
                   "rel_error_one_term": err_one, "rel_error_hbm": err_h}
        units = {"peak": "rad", "amplitude_hbm": "rad", "first_harmonic_hbm": "rad", "frequency_one_term": "rad/s",
                 "frequency_hbm": "rad/s", "frequency_exact": "rad/s", "rel_error_one_term": "1", "rel_error_hbm": "1"}
        omega_linear = float(np.sqrt(tangent_stiffness(joint, np.array(0.0))))
        s = Scalars()
        s.put("frequency_linear", omega_linear, "rad/s")
        s.put("amplitude_max", float(peaks[-1]), "rad")
        s.put("frequency_exact_at_max", float(exact[-1]), "rad/s")
        s.put("frequency_one_term_at_max", float(one[-1]), "rad/s")
        s.put("frequency_hbm_at_max", float(branch.omega[-1]), "rad/s")
        s.put("one_term_rel_error_max", float(np.max(np.abs(err_one))), "1")
        s.put("hbm_rel_error_max", float(np.max(np.abs(err_h))), "1")
        s.put("character", _character(omega_linear, float(exact[-1])))
        return CaseResult.of(Trajectory(None, columns, units), s)
