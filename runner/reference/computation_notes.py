"""What a case's own scalars say about how complete its computation is, in sentences for reasons and reports.

A verdict rests on numbers; when part of the computation behind a case did not finish (the
harmonic-balance continuation of a frequency sweep failed to converge at some frequency and
was restarted past it, or failed as a whole), the reason says so and what that means for the
claim judged: a claim on the continuation's own numbers (its folds, the jumps' distance to
them) may miss what lay in the hole; a claim on the time-domain sweep is unaffected, since a
failed continuation never discards the sweep (runner.kinds.frequency_sweep).
"""

from __future__ import annotations

from typing import Any, Mapping

from .qualitative import finite_number

# parts of the names of manifest columns computed from the multi-harmonic continuation (hbm_fold_low/high are the
# one-term closed form's folds and do not depend on it)
CONTINUATION_MARKS = ("fold_mhbm", "minus_fold", "stability_loss")


def rests_on_continuation(column: str | None) -> bool:
    """Whether a manifest column's value comes from the multi-harmonic continuation."""
    return any(mark in (column or "") for mark in CONTINUATION_MARKS)


def computation_notes(row: Mapping[str, Any], column: str | None = None) -> list[str]:
    """Sentences on the case's incomplete computations; ``column``: the claim's column (None: no claim).

    Read from the row's scalars: ``hbm_gaps`` (failed frequencies), ``hbm_gap_first`` and
    ``hbm_gap_restart`` [rad/s], ``hbm_harmonics`` and ``hbm_error`` (a continuation that
    failed as a whole).
    """
    gaps = finite_number(row.get("hbm_gaps"))
    if not gaps:
        return []
    harmonics = finite_number(row.get("hbm_harmonics"))
    which = f"H = {int(harmonics)} harmonic-balance continuation" if harmonics else "harmonic-balance continuation"
    error = row.get("hbm_error")
    if isinstance(error, str) and error:
        found = (f"the {which} failed as a whole ({error}), so no harmonic-balance curve or fold stands beside "
                 "this case's sweep")
        hole = "it gave nothing here, so this verdict has no continuation value to rest on"
    else:
        first, restart = finite_number(row.get("hbm_gap_first")), finite_number(row.get("hbm_gap_restart"))
        at = f" at ω = {first:.6g} rad/s" if first is not None else ""
        past = f" and restarted at ω = {restart:.6g} rad/s" if restart is not None else " and restarted past it"
        count = f" ({int(gaps)} failed frequencies)" if gaps > 1 else ""
        found = f"the {which} failed to converge{at}{past}{count}: its curve has a hole there and no fold is read across it"
        hole = "a fold inside the hole is missing from it, so this verdict may lack it"
    if column is None:
        return [f"{found}; the time-domain sweep ran in full, only the continuation's numbers (folds, jumps' "
                f"distance to them) may lack what lay there"]
    if rests_on_continuation(column):
        return [f"{found}; {column} comes from that continuation: {hole}"]
    return [f"{found}; {column} comes from the time-domain sweep, which ran in full: this verdict does not depend "
            "on the continuation"]
