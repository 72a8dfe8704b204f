"""`cjoint export STUDY_DIR --format csv|json`: the stored results as CSV (headers `name [unit]`) or JSON."""

from __future__ import annotations

from pathlib import Path


def register(sub) -> None:
    p = sub.add_parser("export", help="write a study's stored results as CSV or JSON (nothing is run)",
                       description="Write the manifest (cases.csv) and every stored case (cases/case-0000.csv, ...) "
                                   "of one study folder as CSV with headers 'name [unit]', or as JSON lists of "
                                   "records; units.json lists every column's unit for both formats. Files are "
                                   "written only inside --out. Exit 2 when STUDY_DIR is not a study folder.")
    p.add_argument("study", type=Path, metavar="STUDY_DIR", help="a study folder (results/<study name>)")
    p.add_argument("--format", dest="fmt", choices=["csv", "json"], default="csv",
                   help="csv (default; headers carry the unit) or json (records, units in units.json)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="folder to write into (default: STUDY_DIR/export/)")
    p.set_defaults(handler=handle)


def handle(args) -> int:
    import sys

    from ..export import export_study

    try:
        done = export_study(args.study, args.fmt, args.out)
    except FileNotFoundError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    cases = sum(1 for f in done.files if f.parent.name == "cases")
    print(f"exported {args.study.name}: manifest and {cases} cases as {args.fmt} -> {done.folder.resolve()}")
    return 0
