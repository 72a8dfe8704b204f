"""`cjoint report DIR`: regenerate report.html of every study and the index from stored results."""

from __future__ import annotations

from pathlib import Path


def register(sub) -> None:
    from ..paths import REFERENCE_DIR

    p = sub.add_parser("report", help="regenerate the HTML reports from stored results (nothing is run)",
                       description="Write report.html and verdicts.json for every study folder under DIR and "
                                   "DIR/index.html over them, comparing the stored results with the reference claims the studies name. "
                                   "DIR may also be one study folder (only its report is written). Exit 2 when DIR "
                                   "holds no stored study or a claims file is invalid (the reports are written "
                                   "all the same, with the error).")
    p.add_argument("folder", type=Path, metavar="DIR", help="results folder (or one study folder)")
    p.add_argument("--reference", type=Path, default=REFERENCE_DIR, metavar="DIR",
                   help="folder of the reference claims files (default: results/reference/ of the project)")
    p.set_defaults(handler=handle)


def handle(args) -> int:
    import sys

    from ..report import REPORT_NAME, Reports, study_folders, write_reports, write_study_report

    folder: Path = args.folder
    if (folder / "cases.parquet").is_file():
        report = write_study_report(folder, args.reference)
        written = Reports(folder / REPORT_NAME, [report])
    elif folder.is_dir() and study_folders(folder):
        written = write_reports(folder, args.reference)
    else:
        print(f"error: {folder} holds no stored study (no */cases.parquet)", file=sys.stderr)
        return 2
    print(summary(written))
    for error in written.errors:
        print(f"error: {error}", file=sys.stderr)
    return 2 if written.errors else 0


def summary(written) -> str:
    """One line: where the report is and how the claims came out."""
    from ..compare.verdict import Verdict

    claims = [c for s in written.studies for c in s.claims]
    counts = ", ".join(f"{sum(c.verdict is v for c in claims)} {v}" for v in Verdict)
    return f"report: {written.index.resolve()} ({len(written.studies)} studies, {len(claims)} claims: {counts})"
