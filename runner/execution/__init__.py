"""Run a study's cases: in this process, in local worker processes, or on Dask.

- ``tasks``: a case as plain data (``CaseTask``), its key, the run options;
- ``worker``: what runs in a worker (a chunk, batch by batch, each case's file written);
- ``records``: what comes back (``CaseRecord``) and the manifest's fixed columns;
- ``chunks``: how tasks are cut for the schedulers;
- ``local_pool`` and ``dask_cluster``: the two executors, in ``EXECUTORS``;
- ``faults``: fault injection for the executors' tests.

``execute`` skips a case whose file exists with a matching key and runs the rest.
"""

from __future__ import annotations

import os
from typing import Callable, Iterator

from ..store import StudyStore
from .chunks import chunked
from .dask_cluster import run_dask, start_local_cluster
from .faults import FAULT_ENV
from .local_pool import forkserver_context, run_local
from .records import MANIFEST_COLUMNS, VOLATILE_COLUMNS, CaseRecord, Outcome
from .tasks import CaseTask, RunOptions, case_key
from .worker import cached_record, run_chunk, run_task

__all__ = ["EXECUTORS", "FAULT_ENV", "MANIFEST_COLUMNS", "VOLATILE_COLUMNS", "CaseRecord", "CaseTask", "Outcome",
           "RunOptions", "case_key", "chunked", "execute", "forkserver_context", "run_chunk", "run_task",
           "start_local_cluster"]

EXECUTORS: dict[str, Callable[[list[list[CaseTask]], RunOptions], Iterator[CaseRecord]]] = {
    "local": lambda chunks, opts: run_local(chunks, opts.workers or os.cpu_count() or 1),
    "dask": lambda chunks, opts: run_dask(chunks, opts.workers or os.cpu_count() or 1, opts.scheduler,
                                          opts.store_mode),
}


def execute(tasks: list[CaseTask], store: StudyStore, opts: RunOptions,
            on_record: Callable[[CaseRecord], None] | None = None) -> Outcome:
    """Run what is not cached; KeyboardInterrupt marks the outcome interrupted (files stay whole)."""
    outcome = Outcome()
    todo = []
    for task in tasks:
        cached = None if opts.force else cached_record(store, task)
        if cached:
            outcome.records.append(cached)
            outcome.skipped += 1
            if on_record:
                on_record(cached)
        else:
            todo.append(task)
    if opts.executor not in EXECUTORS:
        raise ValueError(f"unknown executor {opts.executor!r}; known: {sorted(EXECUTORS)}")
    from ..kinds import get_kind

    workers = opts.workers or os.cpu_count() or 1
    chunks = chunked(todo, workers, bool(todo) and get_kind(todo[0].kind).batchable)
    try:
        for record in EXECUTORS[opts.executor](chunks, opts):
            outcome.records.append(record)
            outcome.ran += 1
            if on_record:
                on_record(record)
    except KeyboardInterrupt:
        outcome.interrupted = True
    return outcome
