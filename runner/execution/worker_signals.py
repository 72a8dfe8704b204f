"""Imported by the runner's forkserver only (``local_pool.forkserver_context``): its workers ignore Ctrl-C.

Ctrl-C signals the whole foreground process group. Workers that took it would die with a
KeyboardInterrupt traceback each, or half-way through a case, racing the parent; instead
the parent alone takes it, stops the workers (``local_pool``) and keeps the finished cases.
The forkserver reads the SIGINT disposition after importing its preloaded modules and gives
it to every worker it forks; the guard keeps any other importer's Ctrl-C working.
"""

from __future__ import annotations

import signal
import sys


def _in_forkserver() -> bool:
    return "multiprocessing.forkserver" in sys.modules and sys.argv[:1] == ["-c"]


if _in_forkserver():
    signal.signal(signal.SIGINT, signal.SIG_IGN)
