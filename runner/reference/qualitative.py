"""Qualitative claims: the source's word or value against the software's own classification column.

How a column is read (strings word for word or by the vocabulary's rules, numbers and
bools through the vocabulary) is described in ``runner.reference.evaluate``.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np
import pandas as pd

from ..compare.verdict import Verdict
from ..compare.vocabulary import ClaimError, ClaimKind, Evidence, WordClaim, compare_claim, parse_claim
from .claim_results import CaseVerdict, fmt_value
from .study_results import StudyResults, cell_value


def judge_qualitative(results: StudyResults, claim: Any, row: pd.Series, label: str, _: Any) -> CaseVerdict:
    case = int(row["case"])
    column = results.column(claim.quantity)
    if column is None:
        return CaseVerdict(case, label, Verdict.NOT_COMPARABLE, "", reason=results.no_column(claim.quantity))
    value = cell_value(row, column)
    verdict, found, reason = classify_against(claim.expected, value, row.to_dict(), column)
    if verdict is Verdict.FAIL:
        reason = found_in_data(claim.expected, found, row.to_dict(), column, reason)
    elif not reason:
        reason = f"{column} = {found or 'no value'}"
    return CaseVerdict(case, label, verdict, found, reason=reason)


def found_in_data(expected: Any, found: str, row: Mapping[str, Any], column: str, judged: str = "") -> str:
    """Why a qualitative claim fails, from the case's own numbers; only what its row records is said.

    For a forced response (a row with ``settled_at_period``, ``lyapunov_exponent`` ...): the
    period the orbit settles to and after how many forcing periods, the largest Lyapunov
    exponent and whether its estimate converged, and, when the orbit settles only after a
    long transient, that a record ending before then shows the transient, which a phase
    plane alone takes for chaos. A column ``<name>_response`` (a regime map's named point) is read
    with its own ``<name>_period`` ... Other rows: the column's value against the claimed one.
    """
    parts = [f"the computation finds {column} = {found or 'no value'}, the source says {expected}"]
    own = column[: -len("response")] if column.endswith("_response") else ""
    row = {**row, **{k[len(own):]: v for k, v in row.items() if own and k.startswith(own)}} if own else row
    period = finite_number(row.get("period"))
    settled = finite_number(row.get("settled_at_period"))
    transient = finite_number(row.get("transient_periods"))
    exponent = finite_number(row.get("lyapunov_exponent"))
    if period is not None and period >= 1:
        where = f" after {int(settled)} forcing periods" if settled is not None else ""
        parts.append(f"the stroboscopic points repeat with period {int(period)}{where}")
    elif row.get("max_period") is not None and finite_number(row.get("max_period")) is not None:
        parts.append(f"no period up to {int(finite_number(row['max_period']))} was found")
    if exponent is not None:
        converged = row.get("lyapunov_converged")
        state = "" if not isinstance(converged, (bool, np.bool_)) else (
            " (converged)" if converged else " (not converged: it decides nothing)")
        parts.append(f"the largest Lyapunov exponent is {exponent:.3g} 1/s{state}")
    if (settled is not None and transient is not None and settled > 0 and period is not None and period >= 1
            and _words(expected) in ("chaotic", "chaos", "not periodic")):
        parts.append(f"the first {int(settled)} periods are a transient: a record shorter than that (or one not "
                     f"yet settled) looks irregular in the phase plane, which is how a transient is read as chaos")
    if judged:
        parts.append(judged)
    return "; ".join(parts)


def finite_number(value: Any) -> float | None:
    """A finite number from a manifest cell, or None (missing, NaN, a word or a flag)."""
    if value is None or isinstance(value, (bool, np.bool_, str)):
        return None
    try:
        number = float(value)
    except (TypeError, ValueError):
        return None
    return number if math.isfinite(number) else None


def _words(text: Any) -> str:
    return " ".join(str(text).lower().replace("-", " ").split())


def classify_against(expected: Any, value: Any, row: Mapping[str, Any] | None = None, column: str = ""
                     ) -> tuple[Verdict, str, str]:
    """Does the software's classification ``value`` (one manifest cell of ``column``) agree with ``expected``?"""
    row = row if row is not None else {}
    if isinstance(value, (np.generic,)):
        value = value.item()
    if isinstance(value, bool) and isinstance(expected, str) and column:
        expected = _named_flag(expected, column)
    if isinstance(expected, bool) or isinstance(expected, (int, float)):
        if value is None:
            return Verdict.NOT_COMPARABLE, "no value", "the software has no value for this case"
        if isinstance(value, str):
            same = value.strip().lower() == str(expected).lower()
        elif isinstance(expected, bool):
            same = bool(value) == expected
        else:
            same = math.isclose(float(value), float(expected), rel_tol=1e-9, abs_tol=0.0)
        return Verdict.PASS if same else Verdict.FAIL, fmt_value(value), ""
    words = _parse(str(expected))
    if isinstance(value, str):
        said = _parse(value)
        if words is not None and said is not None:
            evidence = _evidence_of_word(said, row)
            if evidence is not None:  # judged by the vocabulary's rules, with the row's max_period and chaos verdict
                judged = compare_claim(words, evidence)
                return judged.verdict, value, judged.reason
            same = (words.kind, words.period) == (said.kind, said.period)
        else:
            same = " ".join(value.lower().replace("-", " ").split()) == " ".join(
                str(expected).lower().replace("-", " ").split())
        return Verdict.PASS if same else Verdict.FAIL, value, ""
    if words is None:
        if value is None:
            return Verdict.NOT_COMPARABLE, "no value", "the software has no value for this case"
        return (Verdict.NOT_COMPARABLE, fmt_value(value),
                f"{expected!r} is a word, the column holds {type(value).__name__} values")
    evidence = _evidence(words, value, row)
    if evidence is None:
        return Verdict.NOT_COMPARABLE, fmt_value(value), f"{expected!r} cannot be read from a value {value!r}"
    judged = compare_claim(words, evidence)
    return judged.verdict, judged.software or fmt_value(value), judged.reason


def _named_flag(expected: str, column: str) -> str | bool:
    """A word naming a bool column means True ("hardening" of column ``hardening``), "not <name>" False."""
    words = " ".join(expected.lower().replace("_", " ").replace("-", " ").split())
    name = column.rsplit(".", 1)[-1].lower().replace("_", " ")
    if words == name:
        return True
    if words in (f"not {name}", f"no {name}", f"non {name}"):
        return False
    return expected


def _parse(text: str) -> WordClaim | None:
    try:
        claim = parse_claim(text)
    except ClaimError:
        return None
    return None if claim.kind in (ClaimKind.ORDER, ClaimKind.TREND) else claim


def _evidence(words: WordClaim, value: Any, row: Mapping[str, Any]) -> Evidence | None:
    """The vocabulary's evidence from a number or bool cell (see the module docstring)."""
    if value is not None and not isinstance(value, (bool, int, float)):
        return None
    kind = words.kind
    if kind in (ClaimKind.JUMP, ClaimKind.NO_JUMP):
        if value is None:  # e.g. jump_frequency_up NaN: no jump found
            return Evidence(jump=False)
        return Evidence(jump=bool(value) if isinstance(value, bool) else math.isfinite(float(value)))
    if kind in (ClaimKind.CHAOTIC, ClaimKind.NOT_CHAOTIC):
        if value is None:
            return Evidence()
        return Evidence(chaotic=bool(value) if isinstance(value, bool) else float(value) > 0)
    # period, periodic, not periodic
    if isinstance(value, bool):
        return None
    period = int(value) if value is not None and float(value) >= 1 and float(value).is_integer() else None
    # search limit not recorded: a missing period reads "not periodic"
    return Evidence(period=period, max_period=_max_period(row, words.period or 1), chaotic=_chaotic(row))


def _evidence_of_word(said: WordClaim, row: Mapping[str, Any]) -> Evidence | None:
    """Evidence from the software's own word ("period-2", "chaotic", "not periodic") and its row."""
    unknown_limit = 10**9  # "not periodic" with no recorded search limit: no period claim is out of reach
    if said.kind is ClaimKind.PERIOD:
        return Evidence(period=said.period, max_period=_max_period(row, said.period), chaotic=_chaotic(row))
    if said.kind is ClaimKind.NOT_PERIODIC:
        return Evidence(period=None, max_period=_max_period(row, unknown_limit), chaotic=_chaotic(row))
    if said.kind is ClaimKind.CHAOTIC:
        return Evidence(period=None, max_period=_max_period(row, unknown_limit), chaotic=True)
    if said.kind is ClaimKind.NOT_CHAOTIC:
        return Evidence(chaotic=False)
    if said.kind in (ClaimKind.JUMP, ClaimKind.NO_JUMP):
        return Evidence(jump=said.kind is ClaimKind.JUMP)
    return None  # "periodic" without a period: compared as words


def _max_period(row: Mapping[str, Any], default: int) -> int:
    value = row.get("max_period")
    if value is None or isinstance(value, bool) or not np.isfinite(float(value)):
        return int(default)
    return int(value)


def _chaotic(row: Mapping[str, Any]) -> bool | None:
    """The row's chaos verdict: ``chaotic`` True, or False when the Lyapunov estimate converged; else unknown."""
    chaotic = row.get("chaotic")
    if not isinstance(chaotic, (bool, np.bool_)):
        return None
    converged = row.get("lyapunov_converged")
    if not chaotic and isinstance(converged, (bool, np.bool_)) and not converged:
        return None  # an unconverged estimate says nothing
    return bool(chaotic)

