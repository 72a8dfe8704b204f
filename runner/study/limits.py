"""Limits on the work a study may ask for, the known backends, and "did you mean" hints.

A study is refused at validation, with the number it would take, when its sweep expands to
more cases than ``max_cases`` or a simulation would take more fixed steps than ``max_steps``;
both can be raised on the command line (``--max-cases``, ``--max-steps``).
"""

from __future__ import annotations

import difflib
import importlib
import pkgutil
from dataclasses import dataclass

DEFAULT_MAX_CASES = 10_000  # the thesis studies have at most 8; validating 10,000 cases takes seconds
DEFAULT_MAX_STEPS = 50_000_000
DEFAULT_TIME_LIMIT = 900.0  # s of wall-clock time per simulation case without its own time_limit


@dataclass(frozen=True)
class Limits:
    max_cases: int = DEFAULT_MAX_CASES
    max_steps: float = DEFAULT_MAX_STEPS


_current = Limits()


def configure(max_cases: int | None = None, max_steps: float | None = None) -> Limits:
    """Set the limits later loads use (the CLI's --max-cases / --max-steps); None keeps a value."""
    global _current
    _current = Limits(max_cases if max_cases is not None else _current.max_cases,
                      max_steps if max_steps is not None else _current.max_steps)
    return _current


def current() -> Limits:
    return _current


def suggest(word: object, choices) -> str:
    """'; did you mean 'x'?' for a close match among ``choices``, else ''."""
    if not isinstance(word, str):
        return ""
    close = difflib.get_close_matches(word, [str(c) for c in choices], n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


def known_backends(wanted: str | None = None) -> list[str]:
    """The names in the backends registry (runner.backends.BACKENDS).

    A backend registers itself when its module (runner/backends/<name>.py) is imported, so the
    wanted one is imported first; only when it is not there are all modules imported to list them.
    """
    from .. import backends

    registry = backends.BACKENDS
    if wanted is not None and wanted not in registry and wanted.isidentifier() and not wanted.startswith("_"):
        if any(info.name == wanted for info in pkgutil.iter_modules(backends.__path__)):
            importlib.import_module(f"{backends.__name__}.{wanted}")
    if wanted is None or wanted not in registry:
        for info in pkgutil.iter_modules(backends.__path__):
            if not info.name.startswith("_"):
                importlib.import_module(f"{backends.__name__}.{info.name}")
    return sorted(registry)
