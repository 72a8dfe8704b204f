"""Run a study's cases: in this process, in local worker processes, or on Dask.

- ``tasks``: a case as plain data (``CaseTask``), its key, the run options;
- ``worker``: what runs in a worker (a chunk, batch by batch, each case's file written);
- ``records``: what comes back (``CaseRecord``) and the manifest's fixed columns;
- ``chunks``: how tasks are cut for the schedulers;
- ``local_pool`` and ``dask_cluster``: the two executors, in ``EXECUTORS`` (``one_pool_per_run``: a run's
  studies share one local pool);
- ``faults``: fault injection for the executors' tests.

``execute`` skips a case whose file exists with a matching key and runs the rest.
"""

from __future__ import annotations

import os
from typing import Callable, Iterator

from ..locations import is_url
from ..store import StudyStore
from .chunks import chunked
from .dask_cluster import run_dask, start_local_cluster
from .faults import FAULT_ENV
from .local_pool import forkserver_context, one_pool_per_run, run_local
from .records import MANIFEST_COLUMNS, VOLATILE_COLUMNS, CaseRecord, Outcome
from .tasks import CaseTask, RunOptions, case_key
from .worker import reused_record, run_chunk, run_task

__all__ = ["EXECUTORS", "FAULT_ENV", "MANIFEST_COLUMNS", "VOLATILE_COLUMNS", "CaseRecord", "CaseTask", "Outcome",
           "RunOptions", "case_key", "chunked", "execute", "forkserver_context", "one_pool_per_run", "run_chunk", "run_task",
           "start_local_cluster"]

#: executor name -> (chunks, options, on_mode) -> records; ``on_mode(mode, why)`` is told the store mode it chose
EXECUTORS: dict[str, Callable[[list[list[CaseTask]], RunOptions, Callable[[str, str], None]], Iterator[CaseRecord]]] = {
    "local": lambda chunks, opts, on_mode: run_local(chunks, opts.workers or os.cpu_count() or 1),
    "dask": lambda chunks, opts, on_mode: run_dask(chunks, opts.workers or os.cpu_count() or 1, opts.scheduler,
                                                   opts.store_mode, on_mode),
}


def execute(tasks: list[CaseTask], store: StudyStore, opts: RunOptions,
            on_record: Callable[[CaseRecord], None] | None = None) -> Outcome:
    """Run what is not cached; KeyboardInterrupt marks the outcome interrupted (files stay whole).

    A case is reused when its file has the task's key and its content matches the digest
    recorded in it (``StudyStore.verified_case_meta``). A case that fails loses any older file
    of it, so no result of an earlier run passes for this run's. Interrupted, the executor
    stops its workers and the temporary files of the stopped processes are removed."""
    outcome = Outcome()
    todo = []
    reusable = {} if opts.force else store.verified_metas({t.index: t.key for t in tasks})
    for task in tasks:
        cached = reused_record(task, reusable.get(task.index))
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
    if opts.executor == "local":  # the local workers write where the client does
        outcome.store_mode = "url" if is_url(store.root) else "shared"
        outcome.store_mode_reason = f"local worker processes write into {store.location}"

    def on_mode(mode: str, why: str) -> None:
        outcome.store_mode, outcome.store_mode_reason = mode, why

    records = EXECUTORS[opts.executor](chunks, opts, on_mode)
    try:
        for record in records:
            if not record.ok:
                store.remove_case(record.case)
            outcome.records.append(record)
            outcome.ran += 1
            if on_record:
                on_record(record)
    except KeyboardInterrupt:
        outcome.interrupted = True
    finally:
        close = getattr(records, "close", None)
        if close is not None:
            close()  # stops the executor's workers if the loop ended early
    # workers stopped mid-write (Ctrl-C, or the pool's other workers killed after one crashed) leave temporaries
    store.remove_dead_temporaries()
    return outcome
