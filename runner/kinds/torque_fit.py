"""Cable torque law against its cubic fit (thesis Fig. 2.5, Figs. 3.7-3.8, Tables 4.2 and 6.1).

One case: the reconstructed cable law T(delta; N, k, F0) of model.md 2.2 on
[-half_range, half_range], the least-squares tau = a delta + y delta^3 over that range
(a, y, R^2, the residual), the stiffness d tau / d delta, and the pretension F0 at which
the fitted y changes sign for this N, k and range (hardening below, softening above).

A study may give the thesis's published a, y for its case (``published``): the case then
also reports their relative difference and how well the published polynomial describes
the reconstructed law. The law is not tuned to the tables (model.md 2.2); the difference
is the finding. The claims files hold the same published numbers with their sources.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from fmu_src.model import CableGeometry, PolynomialTorque

from ..backends import Trajectory
from ..study.quantities import Q
from ..study.schema import CableTorqueSpec, Strict, StudyBase
from . import NATIVE, CaseResult, Kind, Scalars, register_kind
from ._build import torque_law


class FitRangeSpec(Strict):
    """Symmetric fit range and grid (the thesis does not state its range; model.md 2.2)."""

    half_range: Q("rad", "fit over [-half_range, half_range]", gt=0, le=3.0) = 0.9
    points: int = Field(2001, ge=11, le=200_001, description="uniform grid points of the fit")


class PublishedFitSpec(Strict):
    """The a, y a source printed for this case, shown beside the computed fit."""

    a: Q("N*m/rad", "published linear coefficient")
    y: Q("N*m/rad^3", "published cubic coefficient") = 0.0


class TorqueFitStudy(StudyBase):
    kind: Literal["torque_fit"]
    torque: CableTorqueSpec
    fit: FitRangeSpec = FitRangeSpec()
    published: PublishedFitSpec | None = None


def _rel(value: float, reference: float) -> float:
    return (value - reference) / abs(reference) if reference != 0 else float("nan")


def _r2(target: np.ndarray, model: np.ndarray) -> float:
    return float(1.0 - np.sum((target - model) ** 2) / np.sum((target - target.mean()) ** 2))


@register_kind
class TorqueFit(Kind):
    name = "torque_fit"
    Study = TorqueFitStudy
    backends = NATIVE

    def run_case(self, case: TorqueFitStudy, backend: str | None = None) -> CaseResult:
        from ..analysis.cable_fit import fit_basis, fit_cubic

        spec, h = case.torque, case.fit.half_range
        law = torque_law(spec)
        fit = fit_cubic(law, h, case.fit.points)
        d = fit.delta
        torque = np.asarray(law.torque(d), dtype=float)
        stiffness = np.asarray(law.stiffness(d), dtype=float)
        basis = fit_basis(CableGeometry(spec.l3, spec.lam, spec.lam1), h, case.fit.points)
        cols = {"delta": d, "torque": torque, "fit_torque": torque - fit.residual, "residual": fit.residual,
                "stiffness": stiffness, "fit_stiffness": fit.a + 3.0 * fit.y * d**2}
        units = {"delta": "rad", "torque": "N*m", "fit_torque": "N*m", "residual": "N*m",
                 "stiffness": "N*m/rad", "fit_stiffness": "N*m/rad"}
        s = Scalars()
        s.put("fit_a", fit.a, "N*m/rad")
        s.put("fit_y", fit.y, "N*m/rad^3")
        s.put("r2", fit.r2, "1")
        s.put("rms_residual", fit.rms_residual, "N*m")
        s.put("max_abs_residual", float(np.max(np.abs(fit.residual))), "N*m")
        s.put("behaviour", fit.behaviour)
        s.put("hardening", fit.y > 0)
        s.put("cubic_ratio", fit.y / fit.a, "1/rad^2")
        s.put("stiffness_at_zero", float(law.stiffness(0.0)), "N*m/rad")
        s.put("stiffness_min", float(stiffness.min()), "N*m/rad")
        s.put("stiffness_max", float(stiffness.max()), "N*m/rad")
        s.put("torque_at_edge", float(law.torque(h)), "N*m")
        s.put("F0_sign_change", basis.sign_change_pretension(spec.N, spec.k), "N")
        if case.published is not None:
            pub = PolynomialTorque(case.published.a, case.published.y)
            cols["published_torque"] = np.asarray(pub.torque(d), dtype=float)
            units["published_torque"] = "N*m"
            s.put("a_rel_diff", _rel(fit.a, case.published.a), "1")
            s.put("y_rel_diff", _rel(fit.y, case.published.y), "1")
            s.put("published_r2", _r2(torque, cols["published_torque"]), "1")
            s.put("published_rms_residual", float(np.sqrt(np.mean((torque - cols["published_torque"]) ** 2))), "N*m")
        return CaseResult.of(Trajectory(None, cols, units), s)
