"""``cjoint fmu build [--out DIR]``: build the joint FMUs.

Heavy imports (pythonfmu, fmpy) happen inside the handler so that ``cjoint --help``
stays fast.
"""

from __future__ import annotations

import argparse
from pathlib import Path

DEFAULT_OUT = Path("results") / "fmu"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``fmu`` and its ``build`` subcommand to the cjoint CLI."""
    fmu = subparsers.add_parser("fmu", help="build the joint FMUs (C FMI 2.0 and 3.0, pythonfmu)",
                                description="FMI FMUs of the compliant joint: CompliantJoint.fmu (C, FMI 2.0, "
                                            "co-simulation and model exchange), CompliantJoint3.fmu (C, FMI 3.0, "
                                            "idem) and CompliantJointPy.fmu (pythonfmu, FMI 2.0 co-simulation).")
    fmu_sub = fmu.add_subparsers(dest="fmu_command", metavar="{build}", required=True)
    build = fmu_sub.add_parser(
        "build", help="build CompliantJoint.fmu, CompliantJoint3.fmu (C) and CompliantJointPy.fmu (pythonfmu)",
        description="Build CompliantJointPy.fmu with pythonfmu, and CompliantJoint.fmu (FMI 2.0) and "
                    "CompliantJoint3.fmu (FMI 3.0) with the system C compiler (skipped, with a message, when "
                    "there is none); their win64 DLLs are cross-built with mingw-w64 when it is installed "
                    "(the build says so when it is not).")
    build.add_argument("--out", type=Path, default=DEFAULT_OUT, metavar="DIR",
                       help=f"output folder (default: {DEFAULT_OUT}/)")
    build.add_argument("--cc", default=None, metavar="COMPILER",
                       help="C compiler to use (default: cc, gcc or clang from PATH)")
    build.add_argument("--windows-cc", default=None, metavar="COMPILER",
                       help="win64 cross-compiler (default: x86_64-w64-mingw32-gcc from PATH)")
    build.set_defaults(handler=build_handler)


def build_handler(args: argparse.Namespace) -> int:
    from fmu_src.build import FmuBuildError, build_fmus

    try:
        built = build_fmus(args.out, c_compiler=args.cc, windows_compiler=getattr(args, "windows_cc", None))
    except FmuBuildError as exc:
        print(f"error: {exc}")
        return 1
    for kind, path in built.items():
        print(f"{kind}: {path}")
    return 0
