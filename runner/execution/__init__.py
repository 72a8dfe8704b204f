"""Run a study's cases: in this process, in local worker processes, or on Dask.

- ``tasks``: a case as plain data (``CaseTask``), its key, the run options;
- ``worker``: what runs in a worker (a chunk, batch by batch, each case's file written);
- ``records``: what comes back (``CaseRecord``) and the manifest's fixed columns;
- ``chunks``: how tasks are cut for the schedulers;
- ``local_pool`` and ``dask_cluster``: the two executors, in ``EXECUTORS`` (``one_pool_per_run``: a run's
  studies share one local pool);
- ``faults``: fault injection for the executors' tests.

``execute`` skips a case whose stored copy has a matching key and an intact content, runs the
rest (each batch of cases written as one file) and settles the folder: each case in one file.
Its two ends, ``plan_execution`` and ``settle_execution``, are also used by ``runner.pipeline``,
which runs the cases of several studies at once on the run's pool (``local_pool.PoolScheduler``).
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass, replace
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
           "Plan", "RunOptions", "case_key", "chunked", "execute", "forkserver_context", "one_pool_per_run",
           "plan_execution", "run_chunk", "run_task", "settle_execution", "start_local_cluster"]

#: executor name -> (chunks, options, on_mode) -> records; ``on_mode(mode, why)`` is told the store mode it chose
EXECUTORS: dict[str, Callable[[list[list[CaseTask]], RunOptions, Callable[[str, str], None]], Iterator[CaseRecord]]] = {
    "local": lambda chunks, opts, on_mode: run_local(chunks, opts.workers or os.cpu_count() or 1),
    "dask": lambda chunks, opts, on_mode: run_dask(chunks, opts.workers or os.cpu_count() or 1, opts.scheduler,
                                                   opts.store_mode, on_mode),
}


@dataclass
class Plan:
    """A study's execution decided: the cases reused (their records already in ``outcome``) and the chunks
    of the cases to run, in the order the executors take them."""

    outcome: Outcome
    chunks: list[list[CaseTask]]


def plan_execution(tasks: list[CaseTask], store: StudyStore, opts: RunOptions) -> Plan:
    """Decide what runs: a case is reused when a stored copy has the task's key and its content matches
    the digest recorded for it (``StudyStore.verified_metas``, footers first); the others are cut into
    chunks (``chunked``) whose batch files get a new generation. Cases stored in the previous layout
    (one file per case) are not reused: they are recomputed into batches."""
    if opts.executor not in EXECUTORS:
        raise ValueError(f"unknown executor {opts.executor!r}; known: {sorted(EXECUTORS)}")
    outcome = Outcome()
    todo = []
    legacy = len(store.legacy_files())
    if legacy:
        print(f"{store.name}: {legacy} case file(s) of the previous layout (one file per case) in "
              f"{store.location}: their cases are recomputed into batch files", file=sys.stderr, flush=True)
    reusable = {} if opts.force else store.verified_metas({t.index: t.key for t in tasks})
    generation = store.next_generation()
    for task in (replace(t, generation=generation) for t in tasks):
        cached = reused_record(task, reusable.get(task.index))
        if cached:
            outcome.records.append(cached)
            outcome.skipped += 1
        else:
            todo.append(task)
    from ..kinds import get_kind

    workers = opts.workers or os.cpu_count() or 1
    chunks = chunked(todo, workers, bool(todo) and get_kind(todo[0].kind).batchable)
    if opts.executor == "local":  # the local workers write where the client does
        outcome.store_mode = "url" if is_url(store.root) else "shared"
        outcome.store_mode_reason = f"local worker processes write into {store.location}"
    return Plan(outcome, chunks)


def settle_execution(outcome: Outcome, store: StudyStore) -> None:
    """After the executor stopped (done, interrupted, failed): the temporaries of stopped workers removed and
    the folder settled (``StudyStore.settle``): a case run again loses its older copy, a case that fails loses
    every copy (no result of an earlier run passes for this run's), nothing else is touched."""
    # workers stopped mid-write (Ctrl-C, or the pool's other workers killed after one crashed) leave temporaries
    store.remove_dead_temporaries()
    store.settle({r.case: (r.file if r.ok and r.file else None) for r in outcome.records})


def execute(tasks: list[CaseTask], store: StudyStore, opts: RunOptions,
            on_record: Callable[[CaseRecord], None] | None = None) -> Outcome:
    """Run what is not cached (``plan_execution``) on the run's executor; KeyboardInterrupt marks the outcome
    interrupted (files stay whole); the folder is settled at the end (``settle_execution``).

    Interrupted, the executor stops its workers and the temporary files of the stopped processes
    are removed. ``cjoint run`` of several studies on local workers runs them through
    ``runner.pipeline`` instead, which overlaps the studies on one pool."""
    plan = plan_execution(tasks, store, opts)
    outcome = plan.outcome
    if on_record:
        for cached in outcome.records:
            on_record(cached)

    def on_mode(mode: str, why: str) -> None:
        outcome.store_mode, outcome.store_mode_reason = mode, why

    records = EXECUTORS[opts.executor](plan.chunks, opts, on_mode)
    try:
        for record in records:
            outcome.add(record)
            if on_record:
                on_record(record)
    except KeyboardInterrupt:
        outcome.interrupted = True
    finally:
        close = getattr(records, "close", None)
        if close is not None:
            close()  # stops the executor's workers if the loop ended early
        settle_execution(outcome, store)
    return outcome
