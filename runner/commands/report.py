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
    p.add_argument("--junit", type=Path, default=None, metavar="FILE",
                   help="write JUnit XML to FILE: a testcase per study and claim (classname the study); a failed "
                        "claim is a failure with its worst deviation, one that cannot be judged is skipped")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="what to print: a summary line (text), or every study's verdicts as JSON (json)")
    p.set_defaults(handler=handle)


def handle(args) -> int:
    import json
    import sys

    from ..report import (
        REPORT_NAME,
        Reports,
        study_folders,
        write_reports,
        write_study_report,
    )
    from ..report.ci import reports_json, write_report_junit

    folder: Path = args.folder
    if (folder / "cases.parquet").is_file():
        report = write_study_report(folder, args.reference)
        written = Reports(folder / REPORT_NAME, [report])
    elif folder.is_dir() and study_folders(folder):
        written = write_reports(folder, args.reference)
    else:
        print(f"error: {folder} holds no stored study (no */cases.parquet)", file=sys.stderr)
        return 2
    say = sys.stderr if args.format == "json" else sys.stdout  # with json, stdout holds the JSON only
    if args.format == "json":
        print(json.dumps(reports_json(written.index, written.studies), indent=2, allow_nan=False))
    else:
        print(summary(written))
    if args.junit is not None:
        print(f"junit: {write_report_junit(written.studies, args.junit).resolve()}", file=say)
    for error in written.errors:
        print(f"error: {error}", file=sys.stderr)
    return 2 if written.errors else 0


def summary(written) -> str:
    """One line: where the report is and how the claims came out."""
    from ..compare.verdict import Verdict
    from ..wording import counted

    claims = [c for s in written.studies for c in s.claims]
    counts = ", ".join(f"{sum(c.verdict is v for c in claims)} {v}" for v in Verdict)
    return (f"report: {written.index.resolve()} ({counted(len(written.studies), 'study')}, "
            f"{counted(len(claims), 'claim')}: {counts})")
