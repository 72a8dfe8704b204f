"""The vocabulary of qualitative claims (the thesis's words), judged against the software's own classification.

A claim is a short string in a small vocabulary; ``parse_claim`` turns it into a
``WordClaim`` and ``compare_claim`` checks it against ``Evidence``, the software's findings.
Words are matched case-insensitively.

| kind          | claim strings (examples)                                  | evidence used          |
|---------------|-----------------------------------------------------------|------------------------|
| period        | "period-2", "period 8", "period-1 orbit"                  | period, max_period, chaotic |
| periodic      | "periodic"                                                | period, max_period, chaotic |
| not periodic  | "not periodic", "non-periodic", "aperiodic"               | period, max_period, chaotic |
| chaotic       | "chaos", "chaotic"                                        | chaotic, period        |
| not chaotic   | "not chaotic", "no chaos", "non-chaotic"                  | chaotic, period        |
| jump          | "jump", "jump present", "jumps"                           | jump                   |
| no jump       | "no jump", "no jumps", "jump absent"                      | jump                   |
| order         | "PEA > SEA", "peak power: PEA >= SEA", "y < 0",           | values (by name; a     |
|               | "y3 is negative", "PEA needs more power than SEA"         | number stands for itself) |
| trend         | "peak power falls from softening to hardening",           | sequence (ordered as   |
|               | "amplitude increases"                                     | the claim reads)       |

Evidence fields left at None mean "the software did not determine this", and a claim
that needs them is "not comparable" (never a pass). The period rules follow
``runner.analysis.classify``: ``period`` is the smallest period found, ``max_period``
the largest one examined, so period=None with max_period=16 reads "not periodic up
to 16" while both None reads "not examined". A converged positive Lyapunov exponent
(``chaotic=True``) contradicts any periodic claim; "not periodic" alone does not make
chaos. Trends are strict and step by step: "falls" means every value is below the one
before. Order claims compare the numbers as given (no tolerance); the margin is in the
result's text. An unknown claim string raises ``ClaimError``: a typo in a reference
file should stop the report, not turn into "not comparable".
"""

from __future__ import annotations

import math
import operator
import re
from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .verdict import Verdict


class ClaimError(ValueError):
    """A claim string outside the vocabulary."""


class ClaimKind(str, Enum):
    PERIOD = "period"
    PERIODIC = "periodic"
    NOT_PERIODIC = "not periodic"
    CHAOTIC = "chaotic"
    NOT_CHAOTIC = "not chaotic"
    JUMP = "jump"
    NO_JUMP = "no jump"
    ORDER = "order"
    TREND = "trend"


@dataclass(frozen=True)
class WordClaim:
    """A parsed claim; only the fields of its kind are set."""

    text: str
    kind: ClaimKind
    period: int | None = None  # PERIOD
    left: str | None = None  # ORDER: operand names or numeric literals
    op: str | None = None  # ORDER: one of > >= < <=
    right: str | None = None
    direction: str | None = None  # TREND: "increasing" | "decreasing"
    quantity: str | None = None  # ORDER, TREND: what is compared, for the report
    start: str | None = None  # TREND: "from <start> to <end>", for the report
    end: str | None = None


@dataclass(frozen=True)
class Evidence:
    """What the software found for one case (or one group of cases, for order and trend claims)."""

    period: int | None = None
    max_period: int | None = None
    chaotic: bool | None = None
    jump: bool | None = None
    values: Mapping[str, float] = field(default_factory=dict)
    sequence: Sequence[float] | None = None

    @classmethod
    def from_response(cls, response: Any, max_period: int, **more: Any) -> "Evidence":
        """From a ``runner.analysis.classify.ResponseClass`` classified with ``max_period``.

        The Lyapunov verdict counts only when the estimate converged (chaotic if its
        exponent is positive, not chaotic otherwise); an unconverged or absent estimate
        leaves ``chaotic`` None.
        """
        lyap = response.lyapunov
        chaotic = None
        if lyap is not None and bool(np.all(lyap.converged)):
            chaotic = bool(np.all(lyap.exponent > 0))
        return cls(period=response.period.period, max_period=max_period, chaotic=chaotic, **more)


@dataclass(frozen=True)
class ClaimComparison:
    """Verdict on one claim; ``software`` states the finding it was judged on, in words."""

    claim: WordClaim
    verdict: Verdict
    software: str
    reason: str


# -- parsing ---------------------------------------------------------------------------
_NOUN = r"(?:\s+(?:orbit|motion|response|oscillation|solution|behaviou?r))?"
_OPS: dict[str, Callable[[float, float], bool]] = {">": operator.gt, ">=": operator.ge, "<": operator.lt,
                                                   "<=": operator.le}
_MORE = {"more": ">", "higher": ">", "larger": ">", "greater": ">", "less": "<", "lower": "<", "smaller": "<"}
_UP = ("rises", "rise", "increases", "increase", "increasing", "grows", "grow")
_DOWN = ("falls", "fall", "decreases", "decrease", "decreasing", "drops", "drop", "declines", "decline")

_WORDS: list[tuple[str, ClaimKind]] = [
    (rf"(?:not|non)[-\s]?periodic{_NOUN}|aperiodic{_NOUN}", ClaimKind.NOT_PERIODIC),
    (rf"periodic{_NOUN}", ClaimKind.PERIODIC),
    (rf"not chaotic{_NOUN}|non[-\s]?chaotic{_NOUN}|no chaos", ClaimKind.NOT_CHAOTIC),
    (rf"chaos|chaotic{_NOUN}", ClaimKind.CHAOTIC),
    (r"no jumps?|jumps? absent", ClaimKind.NO_JUMP),
    (r"jumps?(?: present| phenomenon)?", ClaimKind.JUMP),
]
_PERIOD = re.compile(rf"period[-\s]?(\d+){_NOUN}")
_ORDER = re.compile(r"(?:(?P<quantity>[^:<>=]+):\s*)?(?P<left>[^:<>=]+?)\s*(?P<op>>=|<=|>|<)\s*(?P<right>[^<>=]+)")
_SIGN = re.compile(r"(?P<left>.+?)\s+is\s+(?P<sign>positive|negative)", re.IGNORECASE)
_MORE_THAN = re.compile(r"(?P<left>.+?)\s+(?:needs|has|gives|is|shows)\s+(?:a\s+)?(?P<more>" + "|".join(_MORE)
                        + r")\s+(?P<quantity>.*?)\s*than\s+(?P<right>.+)", re.IGNORECASE)
_TREND = re.compile(r"(?P<quantity>.*?)\s*(?:monotonically\s+|strictly\s+)?\b(?P<verb>" + "|".join(_UP + _DOWN)
                    + r")\b(?:\s+from\s+(?P<start>.+?)\s+to\s+(?P<end>.+))?", re.IGNORECASE)


def parse_claim(text: str) -> WordClaim:
    """Read a claim string (see the module docstring for the vocabulary)."""
    raw = " ".join(str(text).split())
    low = raw.lower()
    if m := _PERIOD.fullmatch(low):
        return WordClaim(raw, ClaimKind.PERIOD, period=int(m[1]))
    for pattern, kind in _WORDS:
        if re.fullmatch(pattern, low):
            return WordClaim(raw, kind)
    if m := _ORDER.fullmatch(raw):
        return WordClaim(raw, ClaimKind.ORDER, left=m["left"].strip(), op=m["op"], right=m["right"].strip(),
                     quantity=(m["quantity"] or "").strip() or None)
    if m := _SIGN.fullmatch(raw):
        return WordClaim(raw, ClaimKind.ORDER, left=m["left"].strip(), op=">" if m["sign"].lower() == "positive" else "<",
                     right="0")
    if m := _MORE_THAN.fullmatch(raw):
        return WordClaim(raw, ClaimKind.ORDER, left=m["left"].strip(), op=_MORE[m["more"].lower()],
                     right=m["right"].strip(), quantity=m["quantity"].strip() or None)
    if m := _TREND.fullmatch(raw):
        direction = "increasing" if m["verb"].lower() in _UP else "decreasing"
        return WordClaim(raw, ClaimKind.TREND, direction=direction, quantity=m["quantity"].strip() or None,
                     start=m["start"], end=m["end"])
    raise ClaimError(f"claim {text!r} is not in the vocabulary (see runner.compare.vocabulary)")


# -- judging ---------------------------------------------------------------------------
def compare_claim(claim: str | WordClaim, evidence: Evidence) -> ClaimComparison:
    """Judge one claim against the software's evidence."""
    claim = parse_claim(claim) if isinstance(claim, str) else claim
    judge = {ClaimKind.ORDER: _judge_order, ClaimKind.TREND: _judge_trend,
             ClaimKind.JUMP: _judge_jump, ClaimKind.NO_JUMP: _judge_jump}.get(claim.kind, _judge_dynamics)
    verdict, software, reason = judge(claim, evidence)
    return ClaimComparison(claim, verdict, software, reason)


_Judged = tuple[Verdict, str, str]


def _dynamics_finding(ev: Evidence) -> str:
    parts = []
    if ev.period is not None:
        parts.append(f"period-{ev.period}")
    elif ev.max_period is not None:
        parts.append(f"not periodic up to period-{ev.max_period}")
    if ev.chaotic is not None:
        parts.append("chaotic (converged positive Lyapunov exponent)" if ev.chaotic else "not chaotic (Lyapunov)")
    return ", ".join(parts) or "no period or chaos classification"


def _judge_dynamics(claim: WordClaim, ev: Evidence) -> _Judged:
    found = _dynamics_finding(ev)
    periodic = True if ev.period is not None else (False if ev.max_period is not None or ev.chaotic else None)
    kind = claim.kind
    if kind in (ClaimKind.CHAOTIC, ClaimKind.NOT_CHAOTIC):
        chaotic = ev.chaotic if ev.chaotic is not None else (False if ev.period is not None else None)
        if chaotic is None:
            return Verdict.NOT_COMPARABLE, found, "the software has no chaos verdict for this case"
        holds = chaotic == (kind is ClaimKind.CHAOTIC)
        return _holds(holds), found, ""
    if (kind is ClaimKind.PERIOD and ev.period is None and not ev.chaotic and ev.max_period is not None
            and ev.max_period < claim.period):
        return Verdict.NOT_COMPARABLE, found, f"the software looked for periods up to {ev.max_period} only"
    if periodic is None:
        return Verdict.NOT_COMPARABLE, found, "the software has no period classification for this case"
    if kind is ClaimKind.PERIOD:
        return _holds(ev.period == claim.period), found, ""
    return _holds(periodic == (kind is ClaimKind.PERIODIC)), found, ""


def _judge_jump(claim: WordClaim, ev: Evidence) -> _Judged:
    if ev.jump is None:
        return Verdict.NOT_COMPARABLE, "no jump classification", "the software has no jump verdict for this case"
    return _holds(ev.jump == (claim.kind is ClaimKind.JUMP)), "jump" if ev.jump else "no jump", ""


def _operand(name: str, values: Mapping[str, float]) -> float | None:
    try:
        return float(name)
    except ValueError:
        pass
    folded = {k.lower(): v for k, v in values.items()}
    value = folded.get(name.lower())
    return None if value is None else float(value)


def _judge_order(claim: WordClaim, ev: Evidence) -> _Judged:
    left, right = _operand(claim.left, ev.values), _operand(claim.right, ev.values)
    missing = [n for n, v in ((claim.left, left), (claim.right, right)) if v is None or math.isnan(v)]
    if missing:
        return Verdict.NOT_COMPARABLE, "", f"the software has no value for {', '.join(map(repr, missing))}"
    found = f"{claim.left} = {left:.6g}, {claim.right} = {right:.6g}"
    scale = max(abs(left), abs(right))
    margin = f"difference {left - right:.3g}" + (f" ({(left - right) / scale:+.2%} of the larger)" if scale else "")
    return _holds(_OPS[claim.op](left, right)), found, margin


def _judge_trend(claim: WordClaim, ev: Evidence) -> _Judged:
    if ev.sequence is None or len(ev.sequence) < 2:
        return Verdict.NOT_COMPARABLE, "", "a trend needs an ordered sequence of at least two values"
    seq = np.asarray(ev.sequence, dtype=float)
    found = ", ".join(f"{v:.6g}" for v in seq)
    if not np.all(np.isfinite(seq)):
        return Verdict.NOT_COMPARABLE, found, "the sequence has non-finite values"
    steps = np.diff(seq)
    against = np.flatnonzero(steps <= 0 if claim.direction == "increasing" else steps >= 0)
    reason = "" if against.size == 0 else (
        f"{against.size} of {steps.size} steps go against '{claim.direction}' (first: value {against[0]} -> {against[0] + 1})")
    return _holds(against.size == 0), found, reason


def _holds(holds: bool) -> Verdict:
    return Verdict.PASS if holds else Verdict.FAIL
