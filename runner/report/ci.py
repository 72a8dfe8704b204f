"""The report's verdicts for machines: JUnit XML (``cjoint report --junit``) and JSON (``--format json``).

One testcase per study and claim, classname the study: a pass passes, a fail is a
``failure`` whose message holds the worst deviation with its unit, and a claim that
could not be judged is ``skipped`` with the reason (it proves nothing either way). A
study whose claims could not be judged at all (an invalid claims file, a failed report)
is an ``error``; a study without a claims file is one skipped testcase, so every study
is named.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..compare.verdict import Verdict
from ..junit import Case, write_junit
from ..reference.verdicts_file import ClaimVerdict, StudyVerdicts
from ..wording import with_unit
from . import html as h

SUITE = "cjoint report"


def claim_message(v: ClaimVerdict) -> str:
    """"fail: worst deviation 0.642 s; |3.14159 - 2.5| = 0.642 > 0.05", or for a word "fail: claimed bend:
    softening, computed hardening"."""
    deviation = h.number(v.worst_deviation, 3)
    if deviation:
        found = f"worst deviation {with_unit(deviation, v.deviation_unit, '(dimensionless)')}"
    else:  # a word or an order: what was claimed against what was found
        found = f"claimed {v.statement}" + (f", computed {v.computed}" if v.computed else "")
    parts = [found, v.reason]
    return f"{v.verdict}: " + "; ".join(p for p in parts if p)


def junit_cases(studies: list[StudyVerdicts]) -> list[Case]:
    cases = []
    for s in studies:
        if s.error:
            cases.append(Case(s.study, "claims", "error", s.error))
        elif not s.reference:
            cases.append(Case(s.study, "no reference claims", "skipped", "the study names no claims file"))
        elif not s.claims:
            cases.append(Case(s.study, "claims", "skipped", f"{s.reference} holds no claims for the study"))
        for v in s.claims:
            outcome = {Verdict.PASS: "pass", Verdict.FAIL: "failure"}.get(v.verdict, "skipped")
            detail = f"{v.source}: {v.statement}" + (f" (“{v.quote}”)" if v.quote else "") + (
                f"\ncomputed: {v.computed}" if v.computed else "") + (f"\nwhy: {v.note}" if v.note else "")
            cases.append(Case(s.study, v.claim, outcome, claim_message(v), detail))
    return cases


def write_report_junit(studies: list[StudyVerdicts], path: Path) -> Path:
    return write_junit(path, SUITE, junit_cases(studies))


def reports_json(index: Path, studies: list[StudyVerdicts]) -> dict[str, Any]:
    """What the reports state, as data: each study's verdicts.json content, and the totals."""
    from dataclasses import fields

    claims = [c for s in studies for c in s.claims]
    return {"index": str(Path(index).resolve()),
            "totals": {str(v): sum(c.verdict is v for c in claims) for v in Verdict},
            "errors": [f"{s.study}: {s.error}" for s in studies if s.error],
            "studies": [{**{f.name: getattr(s, f.name) for f in fields(s) if f.name != "claims"},
                         "claims": [c.to_json() for c in s.claims]} for s in studies]}
