"""Basins of attraction of one forcing case over a grid of initial conditions (runner.analysis.basins).

Every initial condition of the grid advances in one RK4 batch; each is labelled by the
attractor (identified by its stroboscopic cycle) it ends on, or as not periodic / escaped.
Case file: one row per initial condition (theta0, omega0, label); manifest: the number of
attractors, their periods and the share of the grid each one takes (``attractor_periods``,
``attractor_shares``: list columns, item k for the attractor labelled k).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from ..backends.base import Trajectory
from ..study.quantities import Q
from ..study.schema import HarmonicSpec, JointSpec, Strict, StudyBase
from . import TIME_DOMAIN, CaseResult, Kind, Scalars, register_kind
from ._build import pendulum


class AxisSpec(Strict):
    start: float
    stop: float
    num: int = Field(ge=2, le=1000)

    def values(self) -> np.ndarray:
        return np.linspace(self.start, self.stop, self.num)


class BasinGridSpec(Strict):
    """Initial angles [rad] and angular velocities [rad/s]."""

    theta: AxisSpec
    omega: AxisSpec


class BasinIntegrationSpec(Strict):
    steps_per_period: int = Field(128, ge=16, le=4096)
    transient_periods: int = Field(300, ge=1)
    window_periods: int = Field(33, ge=3)
    max_period: int = Field(8, ge=1)
    period_rtol: float = Field(1e-5, gt=0, lt=1)
    match_rtol: float = Field(1e-3, gt=0, lt=1, description="two cycles closer than this (relative) are one attractor")


class BasinMapStudy(StudyBase):
    kind: Literal["basin_map"]
    model: JointSpec
    forcing: HarmonicSpec
    grid: BasinGridSpec
    integration: BasinIntegrationSpec = BasinIntegrationSpec()
    escape: Q("rad", "|theta| beyond this counts as escaped", gt=0) = 1e3


@register_kind
class BasinMapKind(Kind):
    name = "basin_map"
    Study = BasinMapStudy
    backends = TIME_DOMAIN  # native RK4 or the FMU's
    list_scalars = {"attractor_periods": "int64", "attractor_shares": "double"}

    def run_case(self, case: BasinMapStudy, backend: str | None = None) -> CaseResult:
        from ..analysis.basins import DIVERGED, NOT_PERIODIC, basin_map
        from ..analysis.forced.period_lanes import engine_for

        spec = case.integration
        joint = pendulum(case.model, case.forcing)
        with np.errstate(over="ignore", invalid="ignore"):
            res = basin_map(joint, case.grid.theta.values(), case.grid.omega.values(), spec.transient_periods,
                            spec.window_periods, spec.steps_per_period, spec.max_period, spec.period_rtol,
                            spec.match_rtol, case.escape, engine_for(backend))
        th, om = np.meshgrid(res.theta0, res.omega0)
        table = {"theta0": th.ravel(), "omega0": om.ravel(), "label": res.labels.ravel()}
        total = res.labels.size
        s = Scalars()
        s.put("attractors", len(res.attractors))
        # list columns (Arrow list<int64> / list<double>), one item per attractor, in the order of the labels
        s.put("attractor_periods", [int(a.period) for a in res.attractors])
        s.put("attractor_shares", [a.count / total for a in res.attractors])
        s.put("largest_basin_share", max((a.count for a in res.attractors), default=0) / total)
        s.put("not_periodic_share", float(np.mean(res.labels == NOT_PERIODIC)))
        s.put("escaped_share", float(np.mean(res.labels == DIVERGED)))
        for k, a in enumerate(res.attractors[:4]):
            s.put(f"attractor{k}_theta", float(a.points[-1, 0]))
            s.put(f"attractor{k}_omega", float(a.points[-1, 1]))
        return CaseResult.of(Trajectory(None, table, {"theta0": "rad", "omega0": "rad/s"}), s)
