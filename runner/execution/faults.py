"""Fault injection for tests of the executors: a chosen case's worker aborts or raises."""

from __future__ import annotations

import os
import time

from .tasks import CaseTask

FAULT_ENV = "CJOINT_FAULT_INJECT"
SLEEP_S = 3.0  # what "sleep" adds to a case


def inject_fault(task: CaseTask) -> None:
    """CJOINT_FAULT_INJECT="abort:<study>:<case>[,...]" makes that case's worker process die with
    SIGABRT, "raise:<study>:<case>" makes it raise, "sleep:<study>:<case>" makes it take
    SLEEP_S longer (a slow batch, for the progress tests). The parent reads the variable and
    ships it in the task, as workers may predate it."""
    spec = task.fault
    if not spec:
        return
    for item in spec.split(","):
        action, _, target = item.partition(":")
        study, _, case = target.rpartition(":")
        if study == task.study and case == str(task.index):
            if action == "abort":
                os.abort()
            if action == "raise":
                raise RuntimeError("fault injected by CJOINT_FAULT_INJECT")
            if action == "sleep":
                time.sleep(SLEEP_S)
