"""``cjoint fmu build [--out DIR]``: build the two joint FMUs.

Heavy imports (pythonfmu, fmpy) happen inside the handler so that ``cjoint --help``
stays fast.
"""

from __future__ import annotations

import argparse
from pathlib import Path

DEFAULT_OUT = Path("results") / "fmu"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``fmu`` and its ``build`` subcommand to the cjoint CLI."""
    fmu = subparsers.add_parser("fmu", help="build the joint FMUs (pythonfmu and C)",
                                description="FMI 2.0 co-simulation FMUs of the compliant joint.")
    fmu_sub = fmu.add_subparsers(dest="fmu_command", metavar="{build}", required=True)
    build = fmu_sub.add_parser(
        "build", help="build CompliantJointPy.fmu (pythonfmu) and CompliantJoint.fmu (C)",
        description="Build CompliantJointPy.fmu with pythonfmu and CompliantJoint.fmu with the system C "
                    "compiler (skipped, with a message, when there is none).")
    build.add_argument("--out", type=Path, default=DEFAULT_OUT, metavar="DIR",
                       help=f"output folder (default: {DEFAULT_OUT}/)")
    build.add_argument("--cc", default=None, metavar="COMPILER",
                       help="C compiler to use (default: cc, gcc or clang from PATH)")
    build.set_defaults(handler=build_handler)


def build_handler(args: argparse.Namespace) -> int:
    from fmu_src.build import FmuBuildError, build_fmus

    try:
        built = build_fmus(args.out, c_compiler=args.cc)
    except FmuBuildError as exc:
        print(f"error: {exc}")
        return 1
    for kind, path in built.items():
        print(f"{kind}: {path}")
    return 0
