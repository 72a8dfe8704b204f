"""What ``cjoint diff`` prints and writes: a short table and a markdown diff report."""

from __future__ import annotations

import math
from pathlib import Path

from ..store import atomic_write_bytes
from .results_diff import ResultsDiff


def write_diff_report(diff: ResultsDiff, path: Path) -> Path:
    """A markdown report of the diff: the verdict, then every column that is not the same."""
    lines = [f"# cjoint diff: {diff.results} against {diff.baseline}", "", diff.summary(), ""]
    lines += ["| study | verdict | case files |", "|---|---|---|"]
    lines += [f"| {s.name} | {s.verdict} | {len(s.cases)} |" for s in diff.studies]
    rows = diff.differences()
    if rows:
        lines += ["", "## Differences", "", "| study | where | column | verdict | worst deviation | at | reason |",
                  "|---|---|---|---|---|---|---|"]
        lines += [f"| {r['study']} | {r['where']} | {r['column']} | {r['verdict']} | {_g(r['worst'])} | {_g(r['at'])} "
                  f"| {str(r['reason']).replace('|', '/')} |" for r in rows]
    atomic_write_bytes(Path(path), ("\n".join(lines) + "\n").encode())
    return Path(path)


def format_table(rows: list[dict], limit: int = 25) -> str:
    """The short table ``cjoint diff`` prints."""
    if not rows:
        return ""
    head = ("study", "where", "column", "verdict", "worst", "reason")
    body = [(r["study"], r["where"], r["column"], r["verdict"], _g(r["worst"]), str(r["reason"])[:90])
            for r in rows[:limit]]
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    out = [fmt.format(*head)] + [fmt.format(*map(str, b)) for b in body]
    if len(rows) > limit:
        out.append(f"... {len(rows) - limit} more in the diff report")
    return "\n".join(out)


def _g(value: float) -> str:
    return "" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.3g}"
