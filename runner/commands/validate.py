"""`cjoint validate FILE...`: check study files without running them."""

from __future__ import annotations

from pathlib import Path


def register(sub) -> None:
    p = sub.add_parser("validate", help="check study files without running them",
                       description="Validate study files (or every *.yaml under folders) against the schema, "
                                   "expanding sweeps, and the reference claims files they name. Exit 0 when all "
                                   "are valid, 2 otherwise.")
    p.add_argument("targets", nargs="+", type=Path, metavar="FILE|DIR", help="study files or folders")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                   help="override a value before validating (repeatable)")
    p.add_argument("--reference", type=Path, default=None, metavar="DIR",
                   help="folder of the reference claims files (default: results/reference/ of the project)")
    p.set_defaults(handler=handle)


def handle(args) -> int:
    from ..reference.claims_file import REFERENCE_DIR, claims_of_study
    from ..study import load_studies, parse_override

    overrides = dict(parse_override(o) for o in args.overrides)
    studies = load_studies(args.targets, overrides)
    for s in studies:  # a broken or mismatched claims file is an error of the study that names it
        claims = claims_of_study(s.name, s.spec.reference, args.reference or REFERENCE_DIR) if s.spec.reference else []
        extra = f", {len(claims)} reference claim{'s' if len(claims) != 1 else ''}" if s.spec.reference else ""
        print(f"ok: {s.path} ({s.kind}, {len(s.cases)} case{'s' if len(s.cases) != 1 else ''}{extra})")
    return 0
