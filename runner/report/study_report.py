"""One study's report.html and verdicts.json: verdicts on its reference claims, figures, cases, parameters,
provenance.

Everything is read from the stored results (manifest, case files, provenance.json,
plots/), so ``cjoint report`` can regenerate it without running anything; verdicts and
claim figures whose inputs are unchanged are kept (``runner.freshness``). The report
writes only report.html, verdicts.json and its own figures (plots/claim-*.png) in the
study folder. The verdict table is drawn from the same ``ClaimVerdict`` records that go
into verdicts.json, so the page and the file cannot disagree.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from ..compare.verdict import Verdict
from ..reference.claim_results import ClaimResult
from ..reference.claims_file import REFERENCE_DIR, claims_of_study
from ..reference.computation_notes import computation_notes
from ..reference.evaluate import StudyResults, evaluate_claims
from ..reference.verdicts_file import ClaimVerdict, StudyVerdicts
from ..frames import distinct_values
from ..freshness import forget, fresh, inputs_digest, record, reference_digest
from ..store import atomic_write_bytes
from ..study.problems import StudyError
from ..wording import counted
from . import html as h
from .claim_table import SCRIPT, VERDICT_HEADERS, verdict_rows, verdict_table
from .figures import scalar_overview, series_overlay

__all__ = ["REPORT_NAME", "VERDICT_HEADERS", "disagreement", "verdict_rows", "write_study_report"]

REPORT_NAME = "report.html"
FIGURE_PREFIX = "claim-"  # report figures in plots/; the kind's own figures keep other names
MAX_CASE_ROWS = 200
SCALAR_CAPTION = "scalar claims: computed against claimed value (claims of value 0 are in the table only)"


def write_study_report(study_dir: Path, reference_dir: Path = REFERENCE_DIR, index_href: str | None = None
                       ) -> StudyVerdicts:
    """Evaluate the study's claims, write its verdicts.json and report.html; returns the verdicts.

    The verdicts and the claim figures are kept as they are when the code, the study's data
    and the reference folder are those they were drawn from (``runner.freshness``);
    report.html, which shows the latest run's provenance and wall times, is always rewritten."""
    results = StudyResults(study_dir)
    digest = inputs_digest(results.dir, "verdicts", reference_digest(reference_dir))
    entry = fresh(results.dir, "verdicts", digest)
    if entry is not None:
        verdicts = StudyVerdicts.read(results.dir)
        figures = {claim: results.dir / name for claim, name in entry["figures"].items()}
    else:
        forget(results.dir, "verdicts")
        verdicts, written, figures = _judge(results, reference_dir)
        base = results.dir.resolve()
        record(results.dir, "verdicts", digest, [written, *figures.values()],
               figures={claim: path.resolve().relative_to(base).as_posix() for claim, path in figures.items()})
    body = _render(results, verdicts, figures, index_href)
    atomic_write_bytes(results.dir / REPORT_NAME, h.page(f"{verdicts.study}: report", body, SCRIPT).encode())
    return verdicts


def _judge(results: StudyResults, reference_dir: Path) -> tuple[StudyVerdicts, Path, dict[str, Path]]:
    """The claims judged against the stored results: verdicts (written to verdicts.json, its path) and figures."""
    meta = results.meta
    manifest = results.manifest
    verdicts = StudyVerdicts(results.name, meta.get("kind", ""), meta.get("title") or "", meta.get("source") or "",
                             meta.get("reference"), len(manifest), int((manifest["status"] == "ok").sum()))
    claim_results: list[ClaimResult] = []
    if verdicts.reference:
        try:
            claims = claims_of_study(results.name, verdicts.reference, reference_dir)
            claim_results = evaluate_claims(results, claims, reference_dir)
        except StudyError as exc:
            verdicts.error = "; ".join(str(p) for p in exc.problems)
    verdicts.claims = [ClaimVerdict.of(r) for r in claim_results]
    written = verdicts.write(results.dir)
    return verdicts, written, _claim_figures(results, claim_results)


def disagreement(v: ClaimVerdict) -> str:
    """The plain sentence for a failed claim: what the source says, what the physics gives, and why."""
    said = f"“{v.quote}”" if v.quote else v.statement
    sentence = (f"{v.source} says {said}" + (f" ({v.statement})" if v.quote else "")
                + f"; the computed physics gives {v.computed or 'otherwise'}")
    details = [v.reason] if v.reason else []
    if not math.isnan(v.fraction_outside) and v.type == "series":
        details.insert(0, f"{h.share(v.fraction_outside)} of the points lie outside the tolerance tube")
    detail = f" ({'; '.join(details)})" if details else ""  # no empty "()" when a claim has no reason to add
    why = v.note or "the claims file records no explanation yet; the cause is not known"
    return f"{sentence}{detail}. Why: {why}"


def _claim_figures(results: StudyResults, claim_results: list[ClaimResult]) -> dict[str, Path]:
    """Draw the report's own figures (after removing stale ones); keys: claim id, or "" for the overview."""
    for stale in results.store.plots_dir.glob(f"{FIGURE_PREFIX}*.png"):
        stale.unlink()
    results.store.plots_dir.mkdir(exist_ok=True)
    figures: dict[str, Path] = {}
    for r in claim_results:
        if r.claim.type == "series":
            path = series_overlay(r, results.store.plot_path(f"{FIGURE_PREFIX}{r.claim.id}.png"))
            if path:
                figures[r.claim.id] = path
    overview = scalar_overview(claim_results, results.store.plot_path(f"{FIGURE_PREFIX}scalars.png"))
    if overview:
        figures[""] = overview
    return figures


def _render(results: StudyResults, report: StudyVerdicts, figures: dict[str, Path], index_href: str | None) -> str:
    parts = [f"<h1>{h.esc(report.title or report.study)}</h1>"]
    nav = f"{h.link(index_href, 'all studies')} · " if index_href else ""
    parts.append(f'<p class="muted">{nav}study <code>{h.esc(report.study)}</code>, kind <code>{h.esc(report.kind)}</code>'
                 f", source: {h.esc(report.source or 'not stated')}; {report.ok} of {counted(report.cases, 'case')} "
                 "ok.</p>")
    parts.append(_verdict_section(report))
    parts.append(_computation_section(results))
    parts.append(_figure_section(results, report, figures))
    parts.append(_cases_section(results))
    parts.append(_parameter_section(results))
    parts.append(_provenance_section(results))
    return "\n".join(parts)


def _verdict_section(report: StudyVerdicts) -> str:
    out = ["<h2>Comparison with the reference</h2>"]
    if not report.reference:
        out.append("<p>The study names no reference claims file (<code>reference:</code>), so nothing is compared.</p>")
        return "\n".join(out)
    if report.error:
        out.append(f'<p class="error">The claims file <code>{h.esc(report.reference)}</code> could not be used: '
                   f"{h.esc(report.error)}</p>")
        return "\n".join(out)
    counts = ", ".join(f"{report.count(v)} {v}" for v in Verdict)
    out.append(f"<p>{counted(len(report.claims), 'claim')} from <code>{h.esc(report.reference)}</code>: {counts}.</p>")
    out.append(verdict_table(False, verdict_rows(report.study, report.claims)))
    fails = [v for v in report.claims if v.verdict is Verdict.FAIL]
    if fails:
        out.append("<h2>Where the source disagrees with the computed physics</h2>")
        out += [f'<p class="finding"><b>{h.esc(v.claim)}</b>: {h.esc(disagreement(v))}</p>' for v in fails]
    unjudged = [v for v in report.claims if v.verdict is Verdict.NOT_COMPARABLE]
    if unjudged:
        out.append("<h2>Claims that could not be judged</h2><ul>")
        out += [f"<li><b>{h.esc(v.claim)}</b> ({h.esc(v.source)}): {h.esc(v.reason)}"
                + (f" <span class='muted'>Note: {h.esc(v.note)}</span>" if v.note else "") + "</li>"
                for v in unjudged]
        out.append("</ul>")
    return "\n".join(out)


def _computation_section(results: StudyResults) -> str:
    """Cases whose computation is incomplete (a harmonic-balance continuation with gaps), from their scalars."""
    items = [f"<li><b>{h.esc(results.label(row))}</b>: {h.esc(note)}</li>"
             for _, row in results.manifest.iterrows() if row.get("status") == "ok"
             for note in computation_notes(row)]
    if not items:
        return ""
    return "<h2>Where the computation is incomplete</h2><ul>" + "".join(items) + "</ul>"


def _figure_section(results: StudyResults, report: StudyVerdicts, figures: dict[str, Path]) -> str:
    own = sorted(p for p in results.store.plots_dir.glob("*.png") if not p.name.startswith(FIGURE_PREFIX))
    out = ["<h2>Figures</h2>"]
    error = results.dir / "plot_error.json"
    if error.exists():
        out.append(f'<p class="error">The kind\'s plots failed: {h.esc(json.loads(error.read_text()).get("error"))}</p>')
    if not own and not figures:
        return "\n".join(out + ["<p>No figures were drawn for this study.</p>"])
    out += [h.figure(p.relative_to(results.dir).as_posix(), p.stem.replace("_", " ")) for p in own]
    by_id = {v.claim: v for v in report.claims}
    for key, path in figures.items():
        caption = (SCALAR_CAPTION if key == "" else
                   f"{key}: reference, tolerance tube and computed result ({by_id[key].verdict})")
        out.append(h.figure(path.relative_to(results.dir).as_posix(), caption))
    return "\n".join(out)


def _cases_section(results: StudyResults) -> str:
    frame = results.manifest
    swept = [c for c in results.meta.get("swept", []) if c in frame.columns]
    scalars = results.scalar_columns()
    columns = ["case", "status"] + swept + scalars + ["wall_time_s"]
    headers = [_header(c, results.units.get(c, "")) for c in columns] + ["error"]
    rows = []
    for _, row in frame.head(MAX_CASE_ROWS).iterrows():
        cells = [h.td(h.number(row[c]), "num" if isinstance(row[c], float) else "") for c in columns]
        cells.append(h.td(row.get("error") or ""))
        rows.append(h.tr(cells))
    more = (f"<p class='muted'>The first {MAX_CASE_ROWS} of {counted(len(frame), 'case')}; all are in "
            "cases.parquet.</p>"
            if len(frame) > MAX_CASE_ROWS else "")
    return "<h2>Cases and derived scalars</h2>" + h.table(headers, rows) + more


def _parameter_section(results: StudyResults) -> str:
    frame = results.manifest
    swept = set(results.meta.get("swept", []))
    rows = []
    for name in results.parameter_columns():
        if name in swept:
            continue
        values = distinct_values(frame[name])
        value = values[0] if len(values) == 1 else ", ".join(map(h.number, values))
        rows.append(h.tr([h.td(name), h.td(h.number(value)), h.td(results.units.get(name, ""))]))
    note = f"<p class='muted'>Swept: {', '.join(sorted(swept))} (see the cases).</p>" if swept else ""
    return "<h2>Parameters (SI)</h2>" + note + h.table(["parameter", "value", "unit"], rows)


def _provenance_section(results: StudyResults) -> str:
    path = results.dir / "provenance.json"
    if not path.exists():
        return "<h2>Provenance</h2><p>No provenance.json in the study folder.</p>"
    data: dict[str, Any] = json.loads(path.read_text())
    rows = []
    for key, value in data.items():
        if isinstance(value, dict):
            value = ", ".join(f"{k} {v}" for k, v in value.items())
        elif isinstance(value, list):
            value = " ".join(map(str, value))
        rows.append(h.tr([h.td(key), h.td(value)]))
    return "<h2>Provenance</h2>" + h.table(["", ""], rows)


def _header(name: str, unit: str) -> str:
    return f"{name} [{unit}]" if unit else name
