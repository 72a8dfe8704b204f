"""Ctrl-C as one clean stop: exit 130, finished cases kept, no traceback.

Python raises KeyboardInterrupt wherever the main thread happens to be, and some libraries
turn it into their own error on the way out (pydantic, building a model's validator while
a kind is imported, reports ``SchemaError: ... KeyboardInterrupt``). ``interrupt_guard``
remembers that Ctrl-C was pressed, so any error that follows it is reported as the
interrupt it is, not as a failure (exit 1). ``ignoring_interrupts`` starts helper processes
(the forkserver the workers fork from) with Ctrl-C ignored: they inherit that across exec,
and the parent alone stops the run.
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager
from typing import Iterator


class _Seen:
    pressed = False


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


@contextmanager
def interrupt_guard() -> Iterator[None]:
    """Within: Ctrl-C raises KeyboardInterrupt as usual, and an exception that follows it is replaced by one."""
    if not _main_thread():
        yield
        return
    seen = _Seen()

    def handler(signum, frame):
        seen.pressed = True
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield
    except KeyboardInterrupt:
        raise
    except Exception:
        if seen.pressed:
            raise KeyboardInterrupt from None
        raise
    finally:
        signal.signal(signal.SIGINT, previous)


@contextmanager
def ignoring_interrupts() -> Iterator[None]:
    """Ctrl-C ignored within (main thread only): processes started here inherit the ignoring."""
    if not _main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@contextmanager
def deferring_interrupts() -> Iterator[None]:
    """Ctrl-C held back within (main thread only) and raised on leaving: a step that must not be cut
    in two (starting worker processes, which then would run unknown to the parent) is finished first.

    A Python-level handler, not a signal mask: with other threads running, the kernel hands a
    masked SIGINT to one of them and Python still raises in the main thread."""
    if not _main_thread():
        yield
        return
    held: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: held.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if held:
        raise KeyboardInterrupt
