"""What the evaluation of a claim yields: per case (``CaseVerdict``) and per claim (``ClaimResult``).

Plain result objects with the words a report prints (``claim_statement``, ``fmt_value``);
``runner.report.verdicts`` turns them into ``verdicts.json``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..compare.trajectory import TrajectoryComparison
from ..compare.verdict import Verdict
from ..wording import unit_suffix


@dataclass(frozen=True, eq=False)
class SeriesTrace:
    """One case's curve against the reference tube, kept for the report's overlay plot."""

    label: str
    comparison: TrajectoryComparison
    x_ref: np.ndarray
    y_ref: np.ndarray
    x_unit: str
    y_unit: str


@dataclass(frozen=True)
class CaseVerdict:
    """One selected case's outcome."""

    case: int
    label: str
    verdict: Verdict
    found: str  # the software's value or classification, in words
    deviation: float = math.nan
    outside: float = math.nan  # share of points outside (series)
    reason: str = ""
    actual: float = math.nan  # scalar claims: computed and claimed value, in the column's unit
    expected: float = math.nan
    allowed: float = math.nan
    notes: tuple[str, ...] = ()  # what is incomplete in the case's computation (runner.reference.computation_notes)


@dataclass(frozen=True, eq=False)
class ClaimResult:
    """The verdict on one claim, aggregated over the cases it selects."""

    study: str
    claim: Any  # a runner.reference.claims_file claim (ScalarClaim, QualitativeClaim, ...)
    verdict: Verdict
    reason: str
    computed: str
    worst_deviation: float = math.nan
    deviation_unit: str = ""
    fraction_outside: float = math.nan
    cases: tuple[CaseVerdict, ...] = ()
    traces: tuple[SeriesTrace, ...] = field(default=())

    @property
    def statement(self) -> str:
        """What the source claims, in words (for tables and sentences)."""
        return claim_statement(self.claim)

    @property
    def context(self) -> str:
        """The claims file's note: the thesis's context for the claim (not the reason of the verdict;
        ``reason`` says, from the case's own numbers, what the computation found and why it differs)."""
        return getattr(self.claim, "note", "") or ""


def claim_statement(claim: Any) -> str:
    kind = claim.type
    if kind == "scalar":
        tol = ", ".join(f"{n} {v:g}" for n, v in (("rtol", claim.rtol), ("atol", claim.atol)) if v) or "exact"
        return f"{claim.quantity} = {claim.value:g}{unit_suffix(claim.unit)} ({tol})"
    if kind == "qualitative":
        return f"{claim.quantity}: {claim.expected}"
    if kind == "ordering":
        return f"{claim.greater} > {claim.smaller}"
    if kind == "trend":
        return f"{claim.quantity} {claim.expected} along {claim.along}"
    tol = ", ".join(f"{n} {v:g}" for n, v in (("xtol", claim.xtol), ("atol", claim.atol), ("rtol", claim.rtol)) if v)
    return f"{claim.column or claim.y}({claim.x}) follows {claim.file} ({tol})"



def fmt_value(value: Any, unit: str = "") -> str:
    """A value with its unit, numbers to 6 significant digits (no unit printed for a dimensionless "1")."""
    if isinstance(value, (float, np.floating)):
        return f"{value:.6g}{unit_suffix(unit)}"
    return f"{value}{unit_suffix(unit)}"


def listed(items: list[str], sep: str = "; ", most: int = 8) -> str:
    """Items joined, the middle left out when there are many (the report's case table has them all)."""
    if len(items) <= most:
        return sep.join(items)
    return sep.join(items[: most - 2] + [f"... {len(items) - most + 1} more ..."] + items[-1:])

