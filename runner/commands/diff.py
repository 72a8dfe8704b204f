"""`cjoint diff RESULTS BASELINE`: compare two results folders; exit 0 same, 1 regression, 2 cannot compare."""

from __future__ import annotations

from pathlib import Path


def register(sub) -> None:
    from ..paths import DIFF_ATOL, DIFF_RTOL, DIFF_XTOL

    p = sub.add_parser("diff", help="compare a results folder with a baseline (exit 0 same, 1 regression, "
                                    "2 cannot compare)",
                       description="Compare every study of RESULTS with the same study of BASELINE, case by case "
                                   "and column by column: time series by a tolerance tube, numbers by "
                                   "|a - b| <= atol + rtol |b|, everything else exactly, and each claim's verdict where "
                                   "both have a verdicts.json; timings and provenance are ignored. Prints the differences and writes a markdown diff report. Exit 0 when "
                                   "the same, 1 when some value differs (regression), 2 when the folders cannot be "
                                   "compared (missing folder, different studies, missing cases, new columns).")
    p.add_argument("results", type=Path, metavar="RESULTS", help="results folder (e.g. a fresh run)")
    p.add_argument("baseline", type=Path, metavar="BASELINE", help="accepted results (e.g. results/baseline)")
    p.add_argument("--atol", type=float, default=DIFF_ATOL, help=f"absolute tolerance, SI units (default {DIFF_ATOL:g})")
    p.add_argument("--rtol", type=float, default=DIFF_RTOL,
                   help=f"relative tolerance: of |baseline| for numbers, of the baseline's range for series "
                        f"(default {DIFF_RTOL:g})")
    p.add_argument("--xtol", type=float, default=DIFF_XTOL,
                   help=f"tube half-width in time [s], lets events move a little (default {DIFF_XTOL:g})")
    p.add_argument("--report", type=Path, default=None, metavar="PATH",
                   help="where to write the diff report (default: RESULTS/diff-report.md)")
    p.set_defaults(handler=handle)


def handle(args) -> int:
    import sys

    from ..regression.diff_report import format_table, write_diff_report
    from ..regression.results_diff import DiffTolerances, diff_results

    for name in ("atol", "rtol", "xtol"):
        value = getattr(args, name)
        if not value >= 0:
            print(f"error: --{name} must be >= 0, got {value}", file=sys.stderr)
            return 2
    if args.atol == 0 and args.rtol == 0:
        print("error: --atol or --rtol must be > 0 (a tolerance tube of zero height asks for bit equality)",
              file=sys.stderr)
        return 2
    diff = diff_results(args.results, args.baseline, DiffTolerances(args.atol, args.rtol, args.xtol))
    table = format_table(diff.differences())
    if table:
        print(table)
    print(diff.summary())
    for problem in diff.structural:  # in full: the table cuts reasons short, and these name the file to look at
        print(f"cannot compare: {problem}", file=sys.stderr)
    report = args.report or (args.results / "diff-report.md" if args.results.is_dir() else None)
    if report is not None:
        print(f"diff report: {write_diff_report(diff, report).resolve()}")
    return diff.exit_code
