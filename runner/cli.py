"""`cjoint`: the command line. Thin: parse, call, print. Each command is a module in runner/commands."""

from __future__ import annotations

import argparse
import importlib
import os
import sys

COMMANDS = ("run", "validate", "schema", "report", "diff", "fmu", "export")
LIMITED = ("run", "validate")  # the commands that read study files get --max-cases / --max-steps
MAX_SHOWN_PROBLEMS = 40  # over all files; each file already reports at most a handful
MAX_MESSAGE_CHARS = 400


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cjoint",
        description="Nonlinear dynamics of a compliant exoskeleton joint: run declarative YAML studies into "
                    "Parquet results and reports, and build the joint as FMI 2.0 and 3.0 FMUs.",
        epilog="Run 'cjoint COMMAND --help' for a command's options. Set CJOINT_DEBUG=1 for tracebacks.")
    parser.add_argument("--version", action=_VersionAction)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"runner.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"runner.commands.{name}":
                continue  # command not part of this build
            raise
        module.register(sub)
        if name in LIMITED:
            _add_limits(sub.choices[name])
    return parser


def _positive_int(text: str) -> int:
    try:
        value = int(float(text)) if "e" in text.lower() else int(text)
    except (ValueError, OverflowError):
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text[:40]!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError("must be at least 1")
    return value


def _add_limits(p: argparse.ArgumentParser) -> None:
    from .study.limits import DEFAULT_MAX_CASES, DEFAULT_MAX_STEPS

    p.add_argument("--max-cases", type=_positive_int, default=None, metavar="N",
                   help=f"refuse a study whose sweep expands to more than N cases (default {DEFAULT_MAX_CASES:,})")
    p.add_argument("--max-steps", type=_positive_int, default=None, metavar="N",
                   help=f"refuse a simulation that takes more than N fixed steps (default {DEFAULT_MAX_STEPS:.0e})")


class _VersionAction(argparse.Action):
    """--version, read from the package metadata only when asked (importlib.metadata costs ~0.1 s at start-up)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings, dest=dest, default=default, nargs=0,
                         help=help or "show program's version number and exit")

    def __call__(self, parser, namespace, values, option_string=None):
        parser.exit(message=f"{parser.prog} {_version()}\n")


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("compliant-joint")
    except metadata.PackageNotFoundError:
        return "unknown"


def _clip(text: str) -> str:
    from .study.problems import _printable

    text = " ".join(_printable(text).split())
    return text if len(text) <= MAX_MESSAGE_CHARS else text[: MAX_MESSAGE_CHARS - 3] + "..."


def main(argv: list[str] | None = None) -> int:
    try:  # a Ctrl-C while the commands are imported is an interrupt like any other
        parser = build_parser()
        args = parser.parse_args(argv)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    handler = getattr(args, "handler", None)
    if handler is None:
        parser.print_help()
        return 0 if args.command is None else 2
    if args.command in LIMITED:
        from .study.limits import configure

        configure(getattr(args, "max_cases", None), getattr(args, "max_steps", None))
    try:
        code = int(handler(args) or 0)
        sys.stdout.flush()  # a closed pipe shows here, inside the handler below, not at interpreter exit
        return code
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `cjoint schema | head`: the reader left; say nothing more
        _silence_stdout()
        return 141  # 128 + SIGPIPE, what a program killed by the broken pipe would return
    except Exception as exc:
        from .study import StudyError

        if isinstance(exc, StudyError):
            for problem in exc.problems[:MAX_SHOWN_PROBLEMS]:
                print(f"error: {_clip(str(problem))}", file=sys.stderr)
            if len(exc.problems) > MAX_SHOWN_PROBLEMS:
                print(f"error: ... and {len(exc.problems) - MAX_SHOWN_PROBLEMS} more problems", file=sys.stderr)
            return 2
        if os.environ.get("CJOINT_DEBUG"):
            raise
        print(f"error: {type(exc).__name__}: {_clip(str(exc))}", file=sys.stderr)
        return 1
    finally:
        if args.command in LIMITED:
            from .study.limits import configure

            configure(*_default_limits())


def _default_limits() -> tuple[int, int]:
    from .study.limits import DEFAULT_MAX_CASES, DEFAULT_MAX_STEPS

    return DEFAULT_MAX_CASES, DEFAULT_MAX_STEPS


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush does not raise again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):
        pass


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
