"""How the quantitative claim types are judged: scalar and ordering per case, series in a tolerance
tube per case, trend over the selected cases."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..compare.scalar import ScalarTolerance, compare_scalar
from ..compare.trajectory import TubeTolerance, compare_trajectory
from ..compare.verdict import Verdict
from ..compare.vocabulary import ClaimKind, Evidence, WordClaim, compare_claim
from ..units import UnitError, to_si
from .claim_results import CaseVerdict, ClaimResult, SeriesTrace, fmt_value, listed
from .claims_file import resolve
from .reference_data import read_table
from .study_results import StudyResults, cell_value


# -- scalar ---------------------------------------------------------------------------
def judge_scalar(results: StudyResults, claim: Any, row: pd.Series, label: str, _: Any) -> CaseVerdict:
    column = results.column(claim.quantity)
    if column is None:
        return CaseVerdict(int(row["case"]), label, Verdict.NOT_COMPARABLE, "",
                           reason=results.no_column(claim.quantity))
    unit = results.units.get(column, "")
    try:
        factor = to_si(f"1 {claim.unit}", unit) if claim.unit and claim.unit != unit else 1.0
    except UnitError as exc:
        return CaseVerdict(int(row["case"]), label, Verdict.NOT_COMPARABLE, "", reason=str(exc))
    actual = cell_value(row, column)
    comparison = compare_scalar(actual, claim.value * factor, ScalarTolerance(atol=claim.atol * factor, rtol=claim.rtol))
    return CaseVerdict(int(row["case"]), label, comparison.verdict, fmt_value(comparison.actual, unit),
                       comparison.deviation, reason=comparison.reason, actual=comparison.actual,
                       expected=comparison.expected, allowed=comparison.allowed)



# -- ordering -------------------------------------------------------------------------
def judge_ordering(results: StudyResults, claim: Any, row: pd.Series, label: str, _: Any) -> CaseVerdict:
    case = int(row["case"])
    greater, smaller = results.column(claim.greater), results.column(claim.smaller)
    missing = [n for n, c in ((claim.greater, greater), (claim.smaller, smaller)) if c is None]
    if missing:
        return CaseVerdict(case, label, Verdict.NOT_COMPARABLE, "", reason=results.no_column(missing[0]))
    ug, us = results.units.get(greater, ""), results.units.get(smaller, "")
    if ug != us:
        return CaseVerdict(case, label, Verdict.NOT_COMPARABLE, "", reason=f"units differ: {ug!r} and {us!r}")
    g, s = cell_value(row, greater), cell_value(row, smaller)
    if g is None or s is None:
        return CaseVerdict(case, label, Verdict.NOT_COMPARABLE, "", reason="a value is missing")
    g, s = float(g), float(s)
    found = f"{claim.greater} = {fmt_value(g, ug)}, {claim.smaller} = {fmt_value(s, us)}"
    holds = g > s
    return CaseVerdict(case, label, Verdict.PASS if holds else Verdict.FAIL, found,
                       0.0 if holds else s - g, reason=f"difference {g - s:.3g} {ug}".rstrip())


# -- trend ----------------------------------------------------------------------------
def judge_trend(results: StudyResults, claim: Any, rows: pd.DataFrame) -> ClaimResult:
    def nc(reason: str) -> ClaimResult:
        return ClaimResult(results.name, claim, Verdict.NOT_COMPARABLE, reason, "")

    quantity, along = results.column(claim.quantity), results.column(claim.along)
    for name, col in ((claim.quantity, quantity), (claim.along, along)):
        if col is None:
            return nc(results.no_column(name))
    if not pd.api.types.is_numeric_dtype(rows[along].dtype) or pd.api.types.is_bool_dtype(rows[along].dtype):
        return nc(f"{claim.along} is not a number column: a trend needs an order along it")
    if (rows["status"] != "ok").any():
        return nc(f"{int((rows['status'] != 'ok').sum())} selected cases did not run")
    ordered = rows.sort_values(along, kind="stable")
    if ordered[along].duplicated().any():
        return nc(f"several selected cases share a value of {claim.along}: narrow 'where' to one curve")
    seq = ordered[quantity].to_numpy(dtype=float)
    judged = compare_claim(WordClaim(claim.expected, ClaimKind.TREND, direction=claim.expected), Evidence(sequence=seq))
    steps = np.diff(seq)
    against = -steps if claim.expected == "increasing" else steps
    unit = results.units.get(quantity, "")
    along_unit = results.units.get(along, "")
    pairs = listed([f"{fmt_value(float(a))}: {fmt_value(float(q))}" for a, q in zip(ordered[along], seq)], ", ")
    computed = f"{_named(claim.quantity, unit)} at {_named(claim.along, along_unit)} = {pairs}"
    cases = tuple(CaseVerdict(int(r["case"]), results.label(r), judged.verdict, fmt_value(r[quantity], unit))
                  for _, r in ordered.iterrows())
    worst = float(max(0.0, np.max(against))) if against.size else math.nan
    share = float(np.mean(against >= 0)) if against.size else math.nan
    return ClaimResult(results.name, claim, judged.verdict, judged.reason or f"{claim.expected} over {len(seq)} cases",
                       computed, worst, unit, share, cases)


def _named(name: str, unit: str) -> str:
    return f"{name} [{unit}]" if unit else name


# -- series ---------------------------------------------------------------------------
def series_reference(claim: Any, reference_dir: Path) -> tuple[pd.DataFrame, dict[str, str]] | str:
    try:
        path = resolve(claim.file, reference_dir)
        frame, units = read_table(path)
    except FileNotFoundError:  # a sentence naming the file, not "[Errno 2] No such file ..." with a machine path
        return f"the reference series file {claim.file} is not in the reference folder"
    except OSError as exc:
        return f"the reference series file {claim.file} cannot be read: {exc.strerror or type(exc).__name__}"
    except Exception as exc:  # an unreadable file makes the claim not comparable
        return f"reference series {claim.file!r}: {exc}"
    missing = [c for c in (claim.x, claim.y) if c not in frame.columns]
    if missing:
        return f"reference series {claim.file!r} has no column {missing[0]!r} (columns: {', '.join(frame.columns)})"
    return frame, units


def judge_series(results: StudyResults, claim: Any, row: pd.Series, label: str,
            reference: tuple[pd.DataFrame, dict[str, str]]) -> tuple[CaseVerdict, SeriesTrace | None]:
    case = int(row["case"])
    ref, ref_units = reference
    column = claim.column or claim.y
    frame, units = results.case(case)
    missing = [c for c in (claim.x, column) if c not in frame.columns]
    if missing:
        return CaseVerdict(case, label, Verdict.NOT_COMPARABLE, "",
                           reason=f"the case file has no column {missing[0]!r}"), None
    try:
        x_ref = _converted(ref[claim.x], ref_units.get(claim.x, ""), units.get(claim.x, ""))
        y_ref = _converted(ref[claim.y], ref_units.get(claim.y, ""), units.get(column, ""))
    except UnitError as exc:
        return CaseVerdict(case, label, Verdict.NOT_COMPARABLE, "", reason=str(exc)), None
    x, y = frame[claim.x].to_numpy(dtype=float), frame[column].to_numpy(dtype=float)
    x_ref, y_ref = _increasing(x_ref, y_ref)
    x, y = _increasing(x, y)
    tol = TubeTolerance(xtol=claim.xtol, atol=claim.atol, rtol=claim.rtol)
    comparison = compare_trajectory(x_ref, y_ref, x, y, tol)
    verdict = CaseVerdict(case, label, comparison.verdict, f"{comparison.n_points} points compared",
                          comparison.worst_deviation, comparison.fraction_outside, comparison.reason)
    trace = SeriesTrace(label, comparison, x_ref, y_ref, units.get(claim.x, ""), units.get(column, ""))
    return verdict, trace


def _converted(values: pd.Series, unit: str, target: str) -> np.ndarray:
    """Reference values in the result's unit; a column without a unit is SI already (docs/reference-data.md)."""
    array = values.to_numpy(dtype=float)
    if not unit or unit == target:
        return array
    return array * to_si(f"1 {unit}", target)


def _increasing(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A table written from high to low x (a downward frequency sweep) read from low to high."""
    if x.size > 1 and np.all(np.diff(x) <= 0) and x[0] > x[-1]:
        return x[::-1], y[::-1]
    return x, y

