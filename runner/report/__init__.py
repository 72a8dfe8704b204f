"""HTML reports from stored results: per study (report.html, verdicts.json) and an index over a results folder.

    from runner.report import write_reports
    written = write_reports(Path("results"))        # every study folder under results/
    [(s.study, v.claim, v.verdict) for s in written.studies for v in s.claims]

Reports only read results (manifests, case files, provenance, plots) and the claims
files under results/reference/; they write report.html, verdicts.json, index.html and
their own figures (plots/claim-*.png). The index is built from the verdicts.json files;
``runner.report.ci`` turns the verdicts into JUnit XML and JSON for CI. See docs/reports.md.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Mapping

from ..freshness import forget
from ..reference.claims_file import REFERENCE_DIR
from ..reference.verdicts_file import StudyVerdicts
from .index import INDEX_NAME, read_study_verdicts, write_index
from .study_report import REPORT_NAME, disagreement, write_study_report

__all__ = ["INDEX_NAME", "REPORT_NAME", "Reports", "disagreement", "read_study_verdicts", "report_study", "study_folders",
           "write_index", "write_reports", "write_study_report"]


def study_folders(root: Path) -> list[Path]:
    """The study folders directly under a results root (those with a manifest), by name."""
    return sorted(p for p in Path(root).iterdir() if (p / "cases.parquet").is_file())


@dataclass
class Reports:
    """What ``write_reports`` wrote: the index and each study's verdicts."""

    index: Path
    studies: list[StudyVerdicts]

    @property
    def errors(self) -> list[str]:
        """Studies whose claims could not be judged at all (an invalid claims file, a failed report)."""
        return [f"{s.study}: {s.error}" for s in self.studies if s.error]


def write_reports(root: Path, reference_dir: Path = REFERENCE_DIR, studies: Iterable[Path] | None = None,
                  judged: Mapping[str, StudyVerdicts] | None = None) -> Reports:
    """Write every study's report.html and verdicts.json, then the index over them.

    A study whose report cannot be drawn gets a verdicts.json that holds the error, so the
    index lists it and one broken study does not hide the others' verdicts. Studies in
    ``judged`` (by folder name) had their report written already (a run draws each study's
    report with its figures, ``runner.drawing``): their verdicts are taken as they are.
    """
    root = Path(root)
    folders = study_folders(root) if studies is None else list(studies)
    judged = judged or {}
    written = []
    for folder in folders:
        if folder.name in judged:
            written.append(judged[folder.name])
            continue
        verdicts, warning = report_study(folder, reference_dir)
        if warning:
            print(f"warning: {warning}", file=sys.stderr)
        written.append(verdicts)
    return Reports(write_index(root, folders), written)


def report_study(folder: Path, reference_dir: Path = REFERENCE_DIR) -> tuple[StudyVerdicts, str | None]:
    """One study's report and verdicts; a report that fails leaves a verdicts.json holding the error (and the
    warning to show, else None)."""
    folder = Path(folder)
    try:
        return write_study_report(folder, reference_dir, index_href=f"../{INDEX_NAME}"), None
    except Exception as exc:  # noqa: BLE001 - reported, the other studies go on
        forget(folder, "verdicts")  # the verdicts.json below replaces any that was up to date
        failed = StudyVerdicts(folder.name, error=f"report failed: {type(exc).__name__}: {exc}")
        failed.write(folder)
        return failed, f"report of {folder.name} failed: {type(exc).__name__}: {exc}"
