"""The local executor: worker processes forked from a preloaded forkserver; a crash fails one case."""

from __future__ import annotations

from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Iterator

from .records import CaseRecord
from .tasks import CaseTask
from .worker import failed_record, run_chunk, run_task


def forkserver_context():
    """multiprocessing's forkserver, preloaded with the runner and every kind: workers of the local
    pool and of the runner's Dask LocalCluster fork from it ready to run (no fork of a threaded
    parent; imports paid once per process, not once per worker and study)."""
    import multiprocessing as mp

    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload(["runner.execution", "runner.kinds._preload"])
    return ctx


def _pool(workers: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(max_workers=workers, mp_context=forkserver_context())


def run_local(chunks: list[list[CaseTask]], workers: int) -> Iterator[CaseRecord]:
    """Worker processes; a worker that dies (segfault, abort) fails only its own case.

    A dying worker breaks the whole pool, and the pool cannot say which task killed it,
    so every case that was still pending is retried alone in a fresh process: the one
    that dies again is recorded as failed, the others complete.
    """
    if workers <= 1 or len(chunks) <= 1:
        for chunk in chunks:
            yield from run_chunk(chunk)
        return
    suspects: list[CaseTask] = []
    with _pool(min(workers, len(chunks))) as pool:
        pending = {pool.submit(run_chunk, c): c for c in chunks}
        try:
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    chunk = pending.pop(fut)
                    try:
                        yield from fut.result()
                    except BrokenProcessPool:
                        suspects.extend(chunk)
        except BaseException:
            for fut in pending:
                fut.cancel()
            raise
    for task in sorted(suspects, key=lambda t: t.index):
        with _pool(1) as alone:
            try:
                yield alone.submit(run_task, task).result()
            except BrokenProcessPool:
                yield failed_record(task, "worker process died while running this case (crash in native code or abort)")
