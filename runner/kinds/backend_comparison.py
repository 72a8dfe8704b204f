"""The same cases on several backends (native, C FMU, pythonfmu FMU): the largest difference per quantity.

A study of this kind holds ``targets``: single-case study bodies of a time-domain kind
(forced_response, frequency_sweep, amplitude_sweep, basin_map, free_vibration, ...), each
validated by its own kind's schema. Every target runs on every backend of ``backends``; the
first backend is the reference. Per quantity (a numeric derived scalar every backend gives,
finite on the reference) the case reports the largest absolute difference from the
reference (``diff_<q>``, in the quantity's unit) and the relative one (``rdiff_<q>``,
|x - x_ref| / max(|x_ref|, rel_floor)); numeric columns of the case files with the same
length give ``series_<column>`` the same way (largest over the series, relative to the
reference's largest |value|). ``max_rel_diff`` is the largest relative difference of all,
``worst_quantity`` where it is; text and flag scalars (a period label, a bend) must be equal
(``labels_agree``). A quantity a backend cannot give (NaN there, e.g. a Lyapunov exponent on
an FMU) is left out and listed in ``unavailable``. Claims take ``max_rel_diff`` with a tolerance.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from pydantic import Field, model_validator

from ..backends.base import Trajectory
from ..study.schema import StudyBase
from . import NATIVE, CaseResult, Kind, Scalars, check_backend, get_kind, register_kind

SKIPPED = ("_note", "lyapunov_method")  # words that say how a backend computed, not what


def _not_given(result: CaseResult, quantity: str) -> bool:
    """A Lyapunov product of a backend that gave no exponent (an FMU on a case that is not periodic)."""
    exponent = result.scalars.get("lyapunov_exponent")
    missing = exponent is None or (_numeric(exponent) and not np.isfinite(exponent))
    return missing and (quantity.startswith("lyapunov") or quantity == "chaotic")


class BackendComparisonStudy(StudyBase):
    """Run ``targets`` on each of ``backends`` and report the largest differences from the first backend."""

    kind: Literal["backend_comparison"]
    targets: list[dict[str, Any]] = Field(min_length=1, max_length=32,
                                          description="single-case study bodies (kind and its fields, no sweep)")
    backends: list[Literal["native", "fmu", "fmu_py"]] = Field(["native", "fmu", "fmu_py"], min_length=2)
    rel_floor: float = Field(1e-6, gt=0, description="smallest |reference| a relative difference divides by (a "
                                                     "quantity near zero, e.g. the mean of a symmetric orbit, is "
                                                     "compared absolutely)")
    ignore: list[str] = Field(["period_mismatch", "settle_residual_max"],
                              description="scalars not compared: residuals whose value is itself rounding-sized")

    @model_validator(mode="after")
    def _targets(self):
        for i, body in enumerate(self.targets):
            target_study(body, i)
        return self


def target_study(body: dict[str, Any], index: int):
    """Target ``index`` validated by its own kind's schema (the name is made up: targets store nothing)."""
    if "sweep" in body:
        raise ValueError(f"targets[{index}]: a target is one case; list several targets instead of a sweep")
    kind = get_kind(str(body.get("kind")))
    if kind.name == "backend_comparison":
        raise ValueError(f"targets[{index}]: a backend comparison cannot compare backend comparisons")
    return kind, kind.Study.model_validate({"name": f"target{index}", **body})


def _numeric(value: Any) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def _series(traj: Trajectory | None) -> dict[str, np.ndarray]:
    if traj is None:
        return {}
    cols = dict(traj.columns)
    if traj.time is not None:
        cols["time"] = traj.time
    return {k: np.asarray(v, float) for k, v in cols.items() if np.asarray(v).dtype.kind in "fiu"}


@register_kind
class BackendComparison(Kind):
    name = "backend_comparison"
    Study = BackendComparisonStudy
    backends = NATIVE  # the backends compared are the study's own; a --backend override would not mean anything

    def run_case(self, case: BackendComparisonStudy, backend: str | None = None) -> CaseResult:
        check_backend(self, backend)
        ref = case.backends[0]
        rows: dict[str, list] = {"target": [], "backend": [], "quantity": [], "value": []}
        diffs: dict[str, float] = {}
        rdiffs: dict[str, float] = {}
        per_backend = {b: 0.0 for b in case.backends[1:]}
        units: dict[str, str] = {}
        unavailable: set[str] = set()
        labels_differ: set[str] = set()
        for i, body in enumerate(case.targets):
            kind, study = target_study(body, i)
            results = {b: kind.run_case(study, b) for b in case.backends}
            base = results[ref]
            units.update(base.scalar_units)
            for b, res in results.items():
                for q, v in res.scalars.items():
                    if _numeric(v):
                        rows["target"].append(i), rows["backend"].append(b), rows["quantity"].append(q)
                        rows["value"].append(float(v))
            for q, v in base.scalars.items():
                if q.endswith(SKIPPED[0]) or q == SKIPPED[1] or q in case.ignore:
                    continue
                others = {b: results[b].scalars.get(q) for b in case.backends[1:]}
                if any(_not_given(results[b], q) for b in others):
                    unavailable.add(q)
                    continue
                if not _numeric(v):
                    if any(o != v for o in others.values()):
                        labels_differ.add(q)
                    continue
                if not np.isfinite(v):
                    continue
                for b, o in others.items():
                    if o is None or not _numeric(o) or not np.isfinite(o):
                        unavailable.add(q)
                        continue
                    d = abs(float(o) - float(v))
                    r = d / max(abs(float(v)), case.rel_floor)
                    diffs[q], rdiffs[q] = max(diffs.get(q, 0.0), d), max(rdiffs.get(q, 0.0), r)
                    per_backend[b] = max(per_backend[b], r)
            ref_series = _series(base.trajectory)
            for b in case.backends[1:]:
                for col, x in _series(results[b].trajectory).items():
                    y = ref_series.get(col)
                    if y is None or y.shape != x.shape or not np.isfinite(y).any():
                        continue
                    with np.errstate(invalid="ignore"):
                        r = float(np.nanmax(np.abs(x - y)) / max(float(np.nanmax(np.abs(y))), case.rel_floor))
                    r = r if np.isfinite(x).sum() == np.isfinite(y).sum() else float("inf")
                    key = f"series_{col}"
                    rdiffs[key] = max(rdiffs.get(key, 0.0), r)
                    per_backend[b] = max(per_backend[b], r)
        s = Scalars()
        for q in sorted(diffs):
            s.put(f"diff_{q}", diffs[q], units.get(q))
        for q in sorted(rdiffs):
            s.put(f"rdiff_{q}", rdiffs[q], "1")
        worst = max(rdiffs, key=rdiffs.get) if rdiffs else ""
        s.put("max_rel_diff", rdiffs.get(worst, float("nan")), "1")
        s.put("worst_quantity", worst)
        for b, r in per_backend.items():
            s.put(f"max_rel_diff_{b}", r, "1")
        s.put("labels_agree", not labels_differ)
        s.put("labels_differ", ",".join(sorted(labels_differ)))
        s.put("unavailable", ",".join(sorted(unavailable - set(diffs))))
        s.put("quantities_compared", len(rdiffs))
        table = {"target": np.array(rows["target"], int), "backend": np.array(rows["backend"], dtype=str),
                 "quantity": np.array(rows["quantity"], dtype=str), "value": np.array(rows["value"], float)}
        return CaseResult.of(Trajectory(None, table, {}), s)
