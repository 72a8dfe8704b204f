"""What ``cjoint diff`` prints and writes: a short table, a markdown report, JSON and JUnit XML.

Every deviation is printed with the unit of its column (a dimensionless column says so),
so "worst 0.003" never leaves the reader guessing whether that is radians or N·m.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from ..compare.verdict import Verdict
from ..junit import Case, write_junit
from ..store import atomic_write_bytes
from ..wording import with_unit
from .results_diff import ResultsDiff, StudyDiff, worst_of, worst_text

JSON_FORMAT = 1  # bumped when a field of ``diff_json`` changes meaning
WORDS = {0: "same", 1: "regression", 2: "cannot compare"}


def write_diff_report(diff: ResultsDiff, path: Path) -> Path:
    """A markdown report of the diff: the verdict, then every column that is not the same."""
    lines = [f"# cjoint diff: {diff.results} against {diff.baseline}", "", diff.summary(), ""]
    lines += ["| study | verdict | cases |", "|---|---|---|"]
    lines += [f"| {s.name} | {s.verdict} | {len(s.cases)} |" for s in diff.studies]
    lines += [f"| {n} | new, not in the baseline | |" for n in diff.new_studies]
    rows = diff.differences()
    if rows:
        lines += ["", "## Differences", "", "| study | where | column | verdict | worst deviation | at | reason |",
                  "|---|---|---|---|---|---|---|"]
        lines += [f"| {r['study']} | {r['where']} | {r['column']} | {r['verdict']} | {_deviation(r)} | {_g(r['at'])} "
                  f"| {str(r['reason']).replace('|', '/')} |" for r in rows]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(path, ("\n".join(lines) + "\n").encode())
    return path


def format_table(rows: list[dict], limit: int = 25) -> str:
    """The short table ``cjoint diff`` prints."""
    if not rows:
        return ""
    head = ("study", "where", "column", "verdict", "worst", "reason")
    body = [(r["study"], r["where"], r["column"], r["verdict"], _deviation(r), str(r["reason"])[:90])
            for r in rows[:limit]]
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    out = [fmt.format(*head)] + [fmt.format(*map(str, b)) for b in body]
    if len(rows) > limit:
        out.append(f"... {len(rows) - limit} more (--report PATH writes them all)")
    return "\n".join(out)


def diff_json(diff: ResultsDiff) -> dict[str, Any]:
    """The diff as data (``cjoint diff --format json``): strict JSON, NaN written as null."""
    tol = diff.tolerances
    return {
        "format": JSON_FORMAT, "exit_code": diff.exit_code, "verdict": WORDS[diff.exit_code],
        "results": str(diff.results), "baseline": str(diff.baseline),
        "tolerances": {"atol": tol.atol, "rtol": tol.rtol, "xtol": tol.xtol},
        "summary": diff.summary(), "worst": diff.worst(),
        "new_studies": diff.new_studies, "missing_studies": diff.missing_studies, "strict": diff.strict,
        "problems": diff.structural,
        "studies": [{"study": s.name, "verdict": str(s.verdict), "problem": s.problem, "case_files": len(s.cases),
                     "claim_verdicts": len(s.verdicts), "worst": _study_worst(s)} for s in diff.studies],
        "differences": [{k: _finite(v) for k, v in r.items()} for r in diff.differences()],
    }


def diff_json_text(diff: ResultsDiff) -> str:
    return json.dumps(diff_json(diff), indent=2, allow_nan=False)


def junit_cases(diff: ResultsDiff) -> list[Case]:
    """One testcase per compared manifest, case file and claim verdict (classname: the study), and one per
    study that could not be compared, is missing, or is new."""
    cases = [Case("cjoint diff", "folders", "error", p) for p in diff.problems
             if not p.startswith("study ")]  # folder-level problems; per-study ones follow with their study
    cases += [Case(n, "study", "error", "in the baseline but not in the results") for n in diff.missing_studies]
    cases += [Case(n, "study", "error" if diff.strict else "skipped",
                   "not in the baseline: not compared" + (" (--strict)" if diff.strict else ""))
              for n in diff.new_studies]
    for s in diff.studies:
        cases += _study_cases(s)
    return cases


def write_diff_junit(diff: ResultsDiff, path: Path) -> Path:
    return write_junit(path, "cjoint diff", junit_cases(diff))


def _study_cases(s: StudyDiff) -> list[Case]:
    if s.problem:
        return [Case(s.name, "study", "error", s.problem)]
    out = []
    frames = ([("manifest", s.manifest)] if s.manifest else []) + [(f"case {c}", f) for c, f in s.cases.items()]
    for where, frame in frames:
        worst = worst_of([(s.name, where, col) for col in frame.columns.values()])
        lines = [f"{col.column}: {col.verdict}, {_deviation_of(col)}; {col.reason}".replace(", ;", ";")
                 for col in frame.columns.values() if col.verdict is not Verdict.PASS]
        out.append(Case(s.name, where, _outcome(frame.verdict), f"{frame.verdict}: {worst_text(worst)}",
                        "\n".join(lines)))
    out += [Case(s.name, f"case {c}", "error", p) for c, p in s.case_problems.items()]
    out += [Case(s.name, f"claim {v.claim}", _outcome(v.verdict), v.reason) for v in s.verdicts]
    return out


def _study_worst(s: StudyDiff) -> dict | None:
    from .results_diff import column_outcomes

    return worst_of([(s.name, where, col) for where, col in column_outcomes(s)])


def _outcome(verdict: Verdict) -> str:
    return {Verdict.PASS: "pass", Verdict.FAIL: "failure"}.get(verdict, "error")


def _deviation(row: dict) -> str:
    value = _g(row["worst"])
    return with_unit(value, row.get("unit", ""), "(dimensionless)") if value else ""


def _deviation_of(col: Any) -> str:
    value = _g(col.worst_deviation)
    return f"worst {with_unit(value, col.unit, '(dimensionless)')}" if value else "no number"


def _finite(value: Any) -> Any:
    return None if isinstance(value, float) and not math.isfinite(value) else value


def _g(value: float) -> str:
    return "" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.3g}"
