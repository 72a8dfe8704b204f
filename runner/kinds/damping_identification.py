"""Identify the joint damping B (and optionally a, y) from a free-vibration record (thesis Ch. 5.1).

The record is a CSV or Parquet file with columns ``time`` and ``theta`` (units in the CSV
header as ``time [s]`` or in Parquet field metadata; SI when absent), named by ``data``.
A relative path is resolved against the study file's folder when the loader passes it
(validation context ``study_dir``), otherwise against the working directory; the file is
only ever read. The fit is runner.analysis.identification: scipy least squares of the
pendulum model I th'' + B th' + G(th) + a th + y th^3 = 0 released from the record's first
sample, with linearised 95 % confidence intervals and the NRMSE fit percentage that the
thesis quotes ("94.68 % fit", MATLAB idnlgrey).
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Literal

from pydantic import Field, ValidationInfo, field_validator

from ..backends import Trajectory
from ..paths import ROOT
from ..study.quantities import Q
from ..study.schema import GravitySpec, PolynomialTorqueSpec, Strict, StudyBase
from ..study.work import check_angle_record
from . import NATIVE, CaseResult, Kind, register_kind
from ._build import gravity

UNITS = {"B": "N*m*s/rad", "a": "N*m/rad", "y": "N*m/rad^3", "theta0": "rad"}


class IdentifiedModelSpec(Strict):
    """The grey-box pendulum: known inertia and gravity; a, y known or starting values."""

    inertia: Q("kg*m^2", "moment of inertia about the joint axis", gt=0)
    damping_guess: Q("N*m*s/rad", "starting value of B; 0 means 1 % of critical damping", ge=0) = 0.0
    torque: PolynomialTorqueSpec
    gravity: GravitySpec = GravitySpec()


class FitSpec(Strict):
    parameters: Literal["B", "B_a_y"] = Field("B", description="fit B only, or B, a and y")
    fit_initial_angle: bool = Field(True, description="fit the release angle too (the first sample is noisy)")
    omega0: Q("rad/s", "release velocity") = 0.0


class DampingIdentificationStudy(StudyBase):
    kind: Literal["damping_identification"]
    data: str = Field(description="CSV or Parquet file with columns time, theta (relative to the study file)")
    model: IdentifiedModelSpec
    fit: FitSpec = FitSpec()

    @field_validator("data")
    @classmethod
    def _resolve(cls, value: str, info: ValidationInfo) -> str:
        path = Path(value).expanduser()
        if path.suffix.lower() not in (".csv", ".parquet"):
            raise ValueError(f"data must be a .csv or .parquet file, got {value!r}")
        if not path.is_absolute():
            base = Path((info.context or {}).get("study_dir", "."))
            path = base / path
        path = path.resolve()
        if not path.is_file():
            raise ValueError(f"data file {str(path)!r} does not exist")
        check_angle_record(path)  # readable, columns time and theta, finite, time increasing: before anything runs
        # inside the project: stored relative to it, so manifests and case keys do not depend on the checkout
        return path.relative_to(ROOT).as_posix() if path.is_relative_to(ROOT) else str(path)


def data_path(value: str) -> Path:
    """The file a validated ``data`` value names (project-relative or absolute)."""
    path = Path(value)
    return path if path.is_absolute() else ROOT / path


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@register_kind
class DampingIdentification(Kind):
    name = "damping_identification"
    Study = DampingIdentificationStudy
    backends = NATIVE

    def run_case(self, case: DampingIdentificationStudy, backend: str | None = None) -> CaseResult:
        from ..analysis.identification import identify_damping, read_angle_record

        path = data_path(case.data)
        time, theta = read_angle_record(path)
        m = case.model
        res = identify_damping(time, theta, m.inertia, m.torque.a, m.torque.y, gravity(m.gravity),
                               fit_stiffness=case.fit.parameters == "B_a_y", b0=m.damping_guess or None,
                               omega0=case.fit.omega0, fit_initial_angle=case.fit.fit_initial_angle)
        if not res.success:
            raise RuntimeError(f"least squares did not converge: {res.message}")
        scalars: dict = {"fit_percent": res.fit_percent, "residual_std": res.residual_std, "samples": int(time.size),
                         "data_sha256": _sha256(path)}
        units = {"fit_percent": "%", "residual_std": "rad", "samples": "1"}
        for i, name in enumerate(res.names):
            for suffix, values in (("", res.estimate), ("_se", res.standard_error), ("_ci_low", res.ci_low),
                                   ("_ci_high", res.ci_high)):
                scalars[name + suffix] = float(values[i])
                units[name + suffix] = UNITS[name]
        cols = {"theta_measured": theta, "theta_model": res.simulated, "residual": theta - res.simulated}
        return CaseResult(Trajectory(time, cols, {k: "rad" for k in cols}), scalars, units)

    def input_digest(self, case: DampingIdentificationStudy) -> str | None:
        return _sha256(data_path(case.data))
