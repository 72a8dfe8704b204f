"""Verdicts on a study's reference claims, from its stored results (manifest and case files).

Works for any study kind: a claim names manifest columns (``quantity``, ``greater``,
``along``, ...) and selects cases by their parameter values (``where``); series claims
name case-file columns. The comparisons themselves are the pure functions of this
package (scalar tolerances, tolerance tubes, the qualitative vocabulary); this module
only selects, converts units and aggregates over the selected cases:

- each selected case gives its own verdict; the claim's verdict is ``combine`` of them
  (any fail -> fail, else any not comparable -> not comparable), and a selected case
  that did not run (status not ok) counts as not comparable;
- ``worst_deviation`` is the largest deviation over the cases, in ``deviation_unit``;
  ``fraction_outside`` is the share of cases (series: of points) that fail.

Qualitative claims read the software's own classification from the named column,
whatever its type: a string column ("period-2", "hardening") is matched word for word,
or, for the vocabulary of ``runner.compare.vocabulary``, by its rules ("period 2" = "period-2"; the
software's "not periodic" neither confirms nor refutes "chaos" unless the row has a
converged Lyapunov verdict); a
number or bool column is read through the vocabulary: ``period`` as the period found
(NaN or 0: not periodic, up to the row's ``max_period`` when the kind writes one; the
row's ``chaotic``, when its Lyapunov estimate converged, contradicts a periodic claim),
``chaotic`` as a bool or, for a number such as a Lyapunov exponent, "positive", and
``jump`` as a bool or, for a number such as ``jump_frequency_up``, "finite" (a jump
frequency exists). An expected bool or number must equal the column's value, and a word
naming a bool column ("hardening" for the column ``hardening``; "not hardening") stands
for True (False).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..compare.verdict import Verdict, combine
from .claim_results import CaseVerdict, ClaimResult, SeriesTrace, claim_statement, listed
from .claims_file import REFERENCE_DIR
from .computation_notes import computation_notes
from .judges import judge_ordering, judge_scalar, judge_series, judge_trend, series_reference
from .qualitative import classify_against, judge_qualitative
from .study_results import StudyResults, select_cases

__all__ = ["CaseVerdict", "ClaimResult", "SeriesTrace", "StudyResults", "claim_statement", "classify_against",
           "evaluate_claim", "evaluate_claims", "select_cases"]


def evaluate_claims(results: StudyResults, claims: list, reference_dir: Path = REFERENCE_DIR) -> list[ClaimResult]:
    """The verdict on each claim (claims of ``runner.reference.claims_file``), in the file's order."""
    return [evaluate_claim(results, claim, reference_dir) for claim in claims]


def evaluate_claim(results: StudyResults, claim: Any, reference_dir: Path = REFERENCE_DIR) -> ClaimResult:
    def nc(reason: str) -> ClaimResult:
        return ClaimResult(results.name, claim, Verdict.NOT_COMPARABLE, reason, "")

    rows, problem = select_cases(results, claim.where)
    if problem:
        return nc(problem)
    column = _claim_column(results, claim)
    if claim.type == "trend":
        trend = judge_trend(results, claim, rows)
        notes = [f"{results.label(row)}: {n}" for _, row in rows.iterrows() for n in computation_notes(row, column)]
        return replace(trend, reason="; ".join([trend.reason] * bool(trend.reason) + notes)) if notes else trend
    judge: Callable[..., CaseVerdict | tuple[CaseVerdict, SeriesTrace | None]] = {
        "scalar": judge_scalar, "qualitative": judge_qualitative, "ordering": judge_ordering, "series": judge_series}[claim.type]
    context = series_reference(claim, reference_dir) if claim.type == "series" else None
    if isinstance(context, str):
        return nc(context)
    verdicts, traces = [], []
    for _, row in rows.iterrows():
        label = results.label(row)
        if row["status"] != "ok":
            verdicts.append(CaseVerdict(int(row["case"]), label, Verdict.NOT_COMPARABLE, "",
                                        reason=f"the case did not run: {row['status']} {row.get('error') or ''}".strip()))
            continue
        out = judge(results, claim, row, label, context)
        if isinstance(out, tuple):
            out, trace = out
            if trace is not None:
                traces.append(trace)
        notes = tuple(computation_notes(row, column))
        verdicts.append(replace(out, notes=notes) if notes else out)
    return _aggregate(results, claim, verdicts, traces)


def _claim_column(results: StudyResults, claim: Any) -> str:
    """The column a claim is judged on (manifest column, or the case-file column of a series claim)."""
    if claim.type == "series":
        return str(claim.column or claim.y)
    name = claim.quantity if claim.type != "ordering" else claim.greater
    return results.column(name) or name



# -- aggregation ----------------------------------------------------------------------
def _aggregate(results: StudyResults, claim: Any, verdicts: list[CaseVerdict],
               traces: list[SeriesTrace]) -> ClaimResult:
    verdict = combine(v.verdict for v in verdicts)
    judged = [v for v in verdicts if v.verdict is not Verdict.NOT_COMPARABLE]
    deviations = [v.deviation for v in judged if not math.isnan(v.deviation)]
    worst = max(deviations) if deviations else math.nan
    if claim.type == "series":
        points = sum(t.comparison.n_points for t in traces if t.comparison.verdict is not Verdict.NOT_COMPARABLE)
        out = sum(int(np.count_nonzero(t.comparison.deviation > 0)) for t in traces)
        share = out / points if points else math.nan
    else:
        share = sum(v.verdict is Verdict.FAIL for v in judged) / len(judged) if judged else math.nan
    unit = ""
    if claim.type == "scalar":
        column = results.column(claim.quantity)
        unit = results.units.get(column, "") if column else ""
    elif claim.type == "ordering":
        column = results.column(claim.greater)
        unit = results.units.get(column, "") if column else ""
    elif claim.type == "series" and traces:
        unit = traces[0].y_unit
    computed = listed([f"{v.label}: {v.found}" if len(verdicts) > 1 else v.found for v in verdicts if v.found])
    return ClaimResult(results.name, claim, verdict, _reason(verdict, verdicts), computed, worst, unit, share,
                       tuple(verdicts), tuple(traces))




def _reason(verdict: Verdict, verdicts: list[CaseVerdict]) -> str:
    """The judged reason, then what is incomplete in the cases' computations (each case's notes)."""
    if len(verdicts) == 1:
        return "; ".join([verdicts[0].reason] * bool(verdicts[0].reason) + list(verdicts[0].notes))
    counts = {v: sum(c.verdict is v for c in verdicts) for v in Verdict}
    summary = ", ".join(f"{n} {v}" for v, n in counts.items() if n) + f" of {len(verdicts)} cases"
    first = next((c for c in verdicts if c.verdict is verdict and c.reason), None)
    judged = summary + (f"; {first.label}: {first.reason}" if first and verdict is not Verdict.PASS else "")
    return "; ".join([judged] + [f"{c.label}: {n}" for c in verdicts for n in c.notes])

