"""Verdicts as data: ``verdicts.json`` in each study folder, written by the report step.

One file per study: which claims file it was judged against, how many cases ran, and per
claim its id, statement, verdict, worst deviation with unit and reason. The HTML index and
``cjoint diff`` read these files; nobody reads verdicts back out of HTML. NaN numbers are
written as null, so the file is strict JSON.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

from ..compare.verdict import Verdict
from .claim_results import ClaimResult

VERDICTS_NAME = "verdicts.json"
FORMAT = 1  # bumped when a field changes meaning


@dataclass(frozen=True)
class ClaimVerdict:
    """The verdict on one claim, as the reports print it."""

    claim: str  # the claim's id in its claims file
    type: str  # scalar | qualitative | ordering | trend | series
    source: str  # where the source makes the claim
    statement: str  # what it claims, in words
    verdict: Verdict
    computed: str = ""  # what the software found, in words
    worst_deviation: float = math.nan
    deviation_unit: str = ""
    fraction_outside: float = math.nan
    reason: str = ""
    quote: str = ""  # the source's own words
    note: str = ""  # why the claim may not hold (from the claims file)

    @classmethod
    def of(cls, result: ClaimResult) -> ClaimVerdict:
        c = result.claim
        return cls(c.id, c.type, c.source, result.statement, result.verdict, result.computed,
                   float(result.worst_deviation), result.deviation_unit, float(result.fraction_outside),
                   result.reason, c.quote, c.note)

    def to_json(self) -> dict[str, Any]:
        out = asdict(self)
        out["verdict"] = str(self.verdict)
        for name in ("worst_deviation", "fraction_outside"):
            out[name] = None if math.isnan(out[name]) else out[name]
        return out

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> ClaimVerdict:
        known = {f.name for f in fields(cls)}
        values = {k: v for k, v in data.items() if k in known}
        values["verdict"] = Verdict(values["verdict"])
        for name in ("worst_deviation", "fraction_outside"):
            values[name] = math.nan if values.get(name) is None else float(values[name])
        return cls(**values)


@dataclass
class StudyVerdicts:
    """Everything ``verdicts.json`` of one study holds."""

    study: str
    kind: str = ""
    title: str = ""
    source: str = ""
    reference: str | None = None  # the claims file the study names (None: nothing to compare)
    cases: int = 0
    ok: int = 0
    error: str = ""  # the claims could not be judged at all (an invalid claims file, a failed report)
    claims: list[ClaimVerdict] = field(default_factory=list)

    def count(self, verdict: Verdict) -> int:
        return sum(c.verdict is verdict for c in self.claims)

    def write(self, study_dir: Path) -> Path:
        from ..store import atomic_write_bytes

        data = {"format": FORMAT, **{f.name: getattr(self, f.name) for f in fields(self) if f.name != "claims"},
                "claims": [c.to_json() for c in self.claims]}
        path = Path(study_dir) / VERDICTS_NAME
        atomic_write_bytes(path, (json.dumps(data, indent=2, allow_nan=False) + "\n").encode())
        return path

    @classmethod
    def read(cls, study_dir: Path) -> StudyVerdicts:
        """The verdicts of a study folder; ``FileNotFoundError`` when its report was never written."""
        data = json.loads((Path(study_dir) / VERDICTS_NAME).read_text(encoding="utf-8"))
        if data.get("format") != FORMAT:
            raise ValueError(f"{study_dir / VERDICTS_NAME}: format {data.get('format')!r}, expected {FORMAT}")
        known = {f.name for f in fields(cls)} - {"claims"}
        return cls(**{k: v for k, v in data.items() if k in known},
                   claims=[ClaimVerdict.from_json(c) for c in data.get("claims", [])])
