"""`cjoint diff RESULTS BASELINE`: compare two results folders; exit 0 same, 1 regression, 2 cannot compare."""

from __future__ import annotations

from pathlib import Path


def register(sub) -> None:
    from ..paths import DIFF_ATOL, DIFF_RTOL, DIFF_XTOL

    p = sub.add_parser("diff", help="compare a results folder with a baseline (exit 0 same, 1 regression, "
                                    "2 cannot compare)",
                       description="Compare every study of BASELINE with the same study of RESULTS, case by case "
                                   "and column by column: time series by a tolerance tube, numbers by "
                                   "|a - b| <= atol + rtol |b|, everything else exactly, and each claim's verdict "
                                   "where both have a verdicts.json; timings and provenance are ignored. Studies "
                                   "only in RESULTS are listed as new and not compared (--strict: exit 2). Prints "
                                   "the differences and the worst deviation with its unit. Exit 0 when the same, "
                                   "1 when some value differs (regression), 2 when the folders cannot be compared "
                                   "(missing folder, a baseline study missing, missing cases, new columns).")
    p.add_argument("results", type=Path, metavar="RESULTS", help="results folder (e.g. a fresh run)")
    p.add_argument("baseline", type=Path, metavar="BASELINE", help="accepted results (e.g. results/baseline)")
    p.add_argument("--atol", type=float, default=DIFF_ATOL, help=f"absolute tolerance, SI units (default {DIFF_ATOL:g})")
    p.add_argument("--rtol", type=float, default=DIFF_RTOL,
                   help=f"relative tolerance: of |baseline| for numbers, of the baseline's range for series "
                        f"(default {DIFF_RTOL:g})")
    p.add_argument("--xtol", type=float, default=DIFF_XTOL,
                   help=f"tube half-width in time [s], lets events move a little (default {DIFF_XTOL:g})")
    p.add_argument("--strict", action="store_true",
                   help="a study in RESULTS that the baseline does not hold cannot be compared (exit 2)")
    p.add_argument("--report", type=Path, default=None, metavar="PATH",
                   help="write a markdown diff report to PATH (default: none; nothing is written into the "
                        "folders compared)")
    p.add_argument("--junit", type=Path, default=None, metavar="FILE",
                   help="write JUnit XML to FILE (a testcase per compared manifest, case file and claim, "
                        "classname the study) for a CI system's test page")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="what to print: the table and a summary (text), or the whole diff as JSON (json)")
    p.set_defaults(handler=handle)


def handle(args) -> int:
    import sys

    from ..regression.diff_report import (
        diff_json_text,
        format_table,
        write_diff_junit,
        write_diff_report,
    )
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
    diff = diff_results(args.results, args.baseline, DiffTolerances(args.atol, args.rtol, args.xtol), args.strict)
    # with --format json, stdout holds the JSON only; where the files went is said on stderr
    say = sys.stderr if args.format == "json" else sys.stdout
    if args.format == "json":
        print(diff_json_text(diff))
    else:
        table = format_table(diff.differences())
        if table:
            print(table)
        print(diff.summary())
    for problem in diff.structural:  # in full: the table cuts reasons short, and these name the file to look at
        print(f"cannot compare: {problem}", file=sys.stderr)
    if args.report is not None:
        print(f"diff report: {write_diff_report(diff, args.report).resolve()}", file=say)
    if args.junit is not None:
        print(f"junit: {write_diff_junit(diff, args.junit).resolve()}", file=say)
    return diff.exit_code
