"""The index over every study in a results folder: one verdict table over all claims.

Built from each study folder's verdicts.json (``runner.reference.verdicts_file``), not from
objects in memory nor from other HTML pages: the index shows what the files state.
"""

from __future__ import annotations

from pathlib import Path

from ..compare.verdict import Verdict
from ..reference.verdicts_file import VERDICTS_NAME, StudyVerdicts
from ..store import atomic_write_bytes
from ..wording import counted
from . import html as h
from .claim_table import SCRIPT, filter_controls, verdict_rows, verdict_table
from .study_report import REPORT_NAME, disagreement

INDEX_NAME = "index.html"


def read_study_verdicts(folder: Path) -> StudyVerdicts:
    """A study folder's verdicts.json, or a record of why there is none (listed in the index with the error)."""
    try:
        return StudyVerdicts.read(folder)
    except FileNotFoundError:  # a sentence, not "[Errno 2] ..." with a machine path
        return StudyVerdicts(folder.name, error=f"no readable {VERDICTS_NAME}: the study's report was never "
                                                "written (cjoint report writes it)")
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return StudyVerdicts(folder.name, error=f"no readable {VERDICTS_NAME}: {type(exc).__name__}: {exc}")


def write_index(root: Path, folders: list[Path]) -> Path:
    """Write ``root/index.html`` over the given study folders (all studies in the folder, normally)."""
    root = Path(root)
    studies = [(Path(f), read_study_verdicts(Path(f))) for f in folders]
    parts = ["<h1>Results: comparison with the reference data</h1>",
             f'<p class="muted">{counted(len(studies), "study")} in <code>{h.esc(root.resolve())}</code>. '
             "Claims are the sources' statements (thesis tables, figures and text); a fail is a finding, "
             "shown with the reason, not an error of the run.</p>"]
    totals = {v: sum(s.count(v) for _, s in studies) for v in Verdict}
    parts.append(f"<p>{counted(sum(totals.values()), 'claim')} in all: "
                 + ", ".join(f"{n} {v}" for v, n in totals.items()) + ".</p>")
    parts.append("<h2>Studies</h2>")
    rows = []
    for folder, s in studies:
        href = f"{folder.name}/{REPORT_NAME}"
        if not s.reference:
            claims = s.error or "no reference"  # an error without a claims file: the report or its file failed
        elif s.error:
            claims = f"claims file invalid: {s.error}"
        else:
            claims = ", ".join(f"{s.count(v)} {v}" for v in Verdict)
        rows.append(h.tr([h.td(h.link(href, s.study), raw=True), h.td(s.kind), h.td(s.title), h.td(s.source),
                          h.td(f"{s.ok}/{s.cases}", "num"), h.td(claims)], data_study=s.study))
    parts.append(h.table(["study", "kind", "title", "source", "cases ok", "claims"], rows,
                         'id="studies" class="sortable"'))
    parts.append("<h2>Every claim</h2>")
    claim_rows = [row for folder, s in studies for row in verdict_rows(s.study, s.claims, f"{folder.name}/{REPORT_NAME}")]
    parts.append(filter_controls(len(claim_rows)))
    parts.append(verdict_table(True, claim_rows))
    fails = [(s, c) for _, s in studies for c in s.claims if c.verdict is Verdict.FAIL]
    if fails:
        parts.append("<h2>Where the sources disagree with the computed physics</h2>")
        parts += [f'<p class="finding"><b>{h.esc(s.study)} / {h.esc(c.claim)}</b>: {h.esc(disagreement(c))}</p>'
                  for s, c in fails]
    path = root / INDEX_NAME
    atomic_write_bytes(path, h.page("cjoint results", "\n".join(parts), SCRIPT).encode())
    return path
