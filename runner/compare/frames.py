"""Two result tables compared column by column: the core of ``cjoint diff RESULTS BASELINE``.

One call serves both kinds of stored table:

- a case file (time series): the ``x`` column (default "time") is in both tables, and
  every float column is checked by the tolerance tube of ``trajectory.py`` against the
  baseline's column, on the result's own time grid (grids may differ). The tube checks
  only the result's samples inside the baseline's span, so the span of ``x`` itself is
  compared too (its ends to within the tube's xtol). Non-finite values (NaN for an
  undefined value) must sit at the same samples of the same grid; the rest is tubed;
- a manifest or any table of scalars (no ``x`` column): rows are matched by position,
  float columns by assert_allclose (``scalar.py``, NaN in the same cell agrees).

Integer, bool, string, categorical and other non-float columns must be equal cell by
cell. A tolerance given per column overrides the default and picks the method: a
``TubeTolerance`` means the tube, a ``ScalarTolerance`` cell-by-cell allclose (in a
series table that needs identical x columns). The baseline's dtype decides the kind; a
column whose kind changed is "not comparable", as is a column present in only one
table, a column whose unit changed (when units are passed), and every column of two
scalar tables of different lengths. The overall verdict is ``verdict.combine`` of the
columns: any fail -> fail, else any not comparable -> not comparable, else pass.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Iterable, Literal, Mapping

import numpy as np
import pandas as pd

from .scalar import ScalarTolerance, allclose_cells
from .trajectory import TrajectoryComparison, TubeTolerance, compare_trajectory
from .verdict import Verdict, combine

DEFAULT_SERIES_TOLERANCE = TubeTolerance(xtol=0.0, rtol=1e-6, relative_to="range")

Method = Literal["tube", "allclose", "exact", "range", "none"]


@dataclass(frozen=True)
class FrameTolerances:
    """Defaults for series and scalar float columns, and per-column overrides."""

    series: TubeTolerance = DEFAULT_SERIES_TOLERANCE
    scalar: ScalarTolerance = ScalarTolerance()
    per_column: Mapping[str, TubeTolerance | ScalarTolerance] = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class ColumnComparison:
    """One column's outcome. ``worst_at`` is an x value (tube) or a row position (cells)."""

    column: str
    method: Method
    verdict: Verdict
    reason: str
    n_compared: int = 0
    n_failed: int = 0
    worst_deviation: float = np.nan
    worst_at: float = np.nan
    trajectory: TrajectoryComparison | None = None  # the tube, for the report's plot
    unit: str = ""  # the column's unit (the baseline's), which ``worst_deviation`` is in


@dataclass(frozen=True, eq=False)
class FrameComparison:
    """All columns' outcomes (in baseline order, then columns new in the result) and the overall verdict."""

    verdict: Verdict
    columns: dict[str, ColumnComparison]
    series: bool  # True when compared as time series on ``x``

    @property
    def reason(self) -> str:
        counts = pd.Series([str(c.verdict) for c in self.columns.values()]).value_counts()
        return ", ".join(f"{n} {v}" for v, n in counts.items()) or "no columns"

    def summary(self) -> pd.DataFrame:
        """One row per column, for printing or the report's table."""
        return pd.DataFrame([{"column": c.column, "method": c.method, "verdict": str(c.verdict),
                              "n_compared": c.n_compared, "n_failed": c.n_failed,
                              "worst_deviation": c.worst_deviation, "worst_at": c.worst_at, "reason": c.reason}
                             for c in self.columns.values()])


def compare_frames(result: pd.DataFrame, baseline: pd.DataFrame, *, x: str | None = "time",
                   tolerances: FrameTolerances = FrameTolerances(), ignore: Iterable[str] = (),
                   result_units: Mapping[str, str] | None = None,
                   baseline_units: Mapping[str, str] | None = None) -> FrameComparison:
    """Compare ``result`` against ``baseline`` column by column (see the module docstring).

    ``ignore`` names columns left out (e.g. "wall_time_s" of a manifest).
    """
    skip = set(ignore)
    series = x is not None and x in result.columns and x in baseline.columns
    names = [c for c in baseline.columns if c not in skip] + [c for c in result.columns
                                                                if c not in skip and c not in baseline.columns]
    out: dict[str, ColumnComparison] = {}
    if series:
        if x in names:
            names.remove(x)
        out[x] = _x_range(x, result, baseline, tolerances)
    same_length = len(result) == len(baseline)
    for name in names:
        out[name] = _compare_column(name, result, baseline, x if series else None, same_length, tolerances,
                                    result_units, baseline_units)
    units = {**(result_units or {}), **(baseline_units or {})}
    out = {name: replace(c, unit=units.get(name, "")) for name, c in out.items()}
    return FrameComparison(combine(c.verdict for c in out.values()), out, series)


def _compare_column(name: str, result: pd.DataFrame, baseline: pd.DataFrame, x: str | None, same_length: bool,
                    tolerances: FrameTolerances, result_units: Mapping[str, str] | None,
                    baseline_units: Mapping[str, str] | None) -> ColumnComparison:
    def not_comparable(reason: str, method: Method = "none") -> ColumnComparison:
        return ColumnComparison(name, method, Verdict.NOT_COMPARABLE, reason)

    if name not in result.columns:
        return not_comparable("missing in the result")
    if name not in baseline.columns:
        return not_comparable("not in the baseline")
    if result_units is not None and baseline_units is not None:
        ru, bu = result_units.get(name, ""), baseline_units.get(name, "")
        if ru != bu:
            return not_comparable(f"unit changed from {bu!r} to {ru!r}")
    res, base = result[name], baseline[name]
    is_float = pd.api.types.is_float_dtype(base.dtype)
    if is_float != pd.api.types.is_float_dtype(res.dtype):
        return not_comparable(f"dtype changed from {base.dtype} to {res.dtype}")
    tol = tolerances.per_column.get(name) or (
        (tolerances.series if x is not None else tolerances.scalar) if is_float else None)
    if isinstance(tol, TubeTolerance):
        if x is None:
            return not_comparable("a tube needs the x column in both tables", "tube")
        return _tube_column(name, result, baseline, x, tol)
    method: Method = "allclose" if isinstance(tol, ScalarTolerance) else "exact"
    if not same_length:
        return not_comparable(f"lengths differ: {len(result)} rows against {len(baseline)}", method)
    if x is not None and not np.array_equal(result[x].to_numpy(), baseline[x].to_numpy()):
        return not_comparable(f"the {x} columns differ, so cells cannot be matched", method)
    if method == "allclose":
        cells = allclose_cells(res.to_numpy(dtype=float), base.to_numpy(dtype=float), tol)
        ok, deviation = cells.ok, cells.deviation
    else:
        ok, deviation = _equal_cells(res, base), None
    return _cell_column(name, method, ok, deviation)


def _x_range(x: str, result: pd.DataFrame, baseline: pd.DataFrame, tolerances: FrameTolerances) -> ColumnComparison:
    """The x column's span: a tube only checks the result inside the baseline's span, so a longer run must show here."""
    xb, xr = baseline[x].to_numpy(dtype=float), result[x].to_numpy(dtype=float)
    if xb.size == 0 or xr.size == 0 or not (np.all(np.isfinite(xb)) and np.all(np.isfinite(xr))):
        return ColumnComparison(x, "range", Verdict.NOT_COMPARABLE, f"the {x} column is empty or not finite")
    tol = tolerances.per_column.get(x)
    xtol = tol.xtol if isinstance(tol, TubeTolerance) else tolerances.series.xtol
    slack = 1e-9 * max(abs(xb[0]), abs(xb[-1]), xb[-1] - xb[0])
    moved = max(abs(xr[0] - xb[0]), abs(xr[-1] - xb[-1]))
    ok = moved <= xtol + slack
    reason = (f"spans [{xr[0]:.6g}, {xr[-1]:.6g}] like the baseline" if ok else
              f"spans [{xr[0]:.6g}, {xr[-1]:.6g}], the baseline [{xb[0]:.6g}, {xb[-1]:.6g}]")
    return ColumnComparison(x, "range", Verdict.PASS if ok else Verdict.FAIL, reason, 2, 0 if ok else 1, moved,
                            float(xr[-1]))


def _tube_column(name: str, result: pd.DataFrame, baseline: pd.DataFrame, x: str,
                 tol: TubeTolerance) -> ColumnComparison:
    xb, yb = baseline[x].to_numpy(dtype=float), baseline[name].to_numpy(dtype=float)
    xr, yr = result[x].to_numpy(dtype=float), result[name].to_numpy(dtype=float)
    bad_b, bad_r = ~np.isfinite(yb), ~np.isfinite(yr)
    if bad_b.any() or bad_r.any():
        # NaN (an undefined value) where the baseline has NaN too is the same result, as in allclose_cells;
        # anywhere else a value appeared or vanished
        if not (np.array_equal(xb, xr) and np.array_equal(bad_b, bad_r)
                and np.array_equal(yb[bad_b], yr[bad_r], equal_nan=True)):
            n = int(np.count_nonzero(bad_b ^ bad_r)) if xb.shape == xr.shape else int(bad_b.sum() + bad_r.sum())
            return ColumnComparison(name, "tube", Verdict.FAIL, f"non-finite values differ ({n} points)", xr.size, n,
                                    np.inf)
        keep = ~bad_b
        if not keep.any():
            return ColumnComparison(name, "tube", Verdict.PASS, "no finite values in either; the same non-finite values",
                                    xr.size, 0, 0.0)
        xb, yb, xr, yr = xb[keep], yb[keep], xr[keep], yr[keep]
    traj = compare_trajectory(xb, yb, xr, yr, tol)
    n_failed = int(np.count_nonzero(traj.deviation > 0))
    return ColumnComparison(name, "tube", traj.verdict, traj.reason, traj.n_points, n_failed,
                            traj.worst_deviation, traj.worst_x, traj)


def _cell_column(name: str, method: Method, ok: np.ndarray, deviation: np.ndarray | None) -> ColumnComparison:
    n_failed = int(np.count_nonzero(~ok))
    worst_at, worst = np.nan, np.nan
    if n_failed:
        index = int(np.argmax(np.where(ok, -np.inf, deviation))) if deviation is not None else int(np.argmin(ok))
        worst_at = float(index)
        worst = float(deviation[index]) if deviation is not None else np.nan
    elif deviation is not None and deviation.size:
        worst = float(np.max(deviation))
    reason = (f"all {ok.size} cells agree" if not n_failed else
              f"{n_failed} of {ok.size} cells differ; first worst at row {int(worst_at)}")
    return ColumnComparison(name, method, Verdict.FAIL if n_failed else Verdict.PASS, reason, int(ok.size), n_failed,
                            worst, worst_at)


def _equal_cells(res: pd.Series, base: pd.Series) -> np.ndarray:
    """Cell-wise equality by position; missing values (None, NaN, NaT, NA) equal each other."""
    return np.array([_same(u, v) for u, v in zip(res.tolist(), base.tolist())], dtype=bool)


def _missing(v: object) -> bool:
    return v is None or v is pd.NA or v is pd.NaT or (isinstance(v, float) and np.isnan(v))


def _same(u: object, v: object) -> bool:
    if _missing(u) or _missing(v):
        return _missing(u) and _missing(v)
    if isinstance(u, (list, tuple, np.ndarray)) or isinstance(v, (list, tuple, np.ndarray)):
        return np.shape(u) == np.shape(v) and all(_same(a, b) for a, b in zip(np.ravel(np.asarray(u, dtype=object)),
                                                                               np.ravel(np.asarray(v, dtype=object))))
    return type(u) is type(v) and bool(u == v) or (_is_number(u) and _is_number(v) and bool(u == v))


def _is_number(v: object) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))
