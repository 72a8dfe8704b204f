"""The local executor: worker processes forked from a preloaded forkserver; a crash fails one case.

Within ``one_pool_per_run`` (a `cjoint run`, a ``cjoint.run`` call) every study uses one pool,
started on the first study that needs it: a worker's start (its fork, its first imports and
numba kernels loaded) is paid once per run, not once per study, which mattered once most
studies took seconds. The pool never outlives the run, so a run's environment (e.g. the fault
injection of the tests) reaches the workers of that run.
"""

from __future__ import annotations

from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from typing import Any, Iterator

from .records import CaseRecord
from .tasks import CaseTask
from .worker import failed_record, report_batches, run_batches, run_chunk, run_task

STOP_GRACE_S = 2.0  # a worker told to stop that is still alive after this is killed
POLL_S = 0.2  # how often the parent looks for finished batches while chunks run


def forkserver_context():
    """multiprocessing's forkserver, preloaded with the runner and every kind: workers of the local
    pool and of the runner's Dask LocalCluster fork from it ready to run (no fork of a threaded
    parent; imports paid once per process, not once per worker and study). The server and its
    workers ignore Ctrl-C: the server is started here with it ignored (a Ctrl-C during its imports
    printed their traceback), and ``worker_signals`` keeps it so if another caller started it."""
    ctx = start_forkserver()
    _wait_until_ready(ctx)
    return ctx


def start_forkserver():
    """Start the forkserver and its imports without waiting for them (``forkserver_context`` waits): a run
    calls this first, so the server imports on the second core while the run validates and plans."""
    import multiprocessing as mp
    from multiprocessing import forkserver

    from ..interrupts import ignoring_interrupts

    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload(["runner.execution.worker_signals", "runner.execution", "runner.kinds._preload"])
    with ignoring_interrupts():
        forkserver.ensure_running()
    _stop_at_exit(getattr(forkserver._forkserver, "_forkserver_pid", None))
    return ctx


_STOPPING: set[int] = set()


def _stop_at_exit(pid: int | None) -> None:
    """End the forkserver when the runner exits: it ignores Ctrl-C, and after an early Ctrl-C it would
    finish its imports (seconds) before noticing, holding the terminal's output pipes open meanwhile."""
    import atexit
    import os
    import signal

    if pid is None or pid in _STOPPING:
        return
    _STOPPING.add(pid)

    def stop() -> None:
        try:
            os.kill(pid, signal.SIGTERM)
        except OSError:
            pass

    atexit.register(stop)


_READY: set[int] = set()  # forkservers (by pid) known to have finished their imports


def _noop() -> None:
    """What the readiness probe runs."""


def _wait_until_ready(ctx) -> None:
    """Start one trivial process: it returns once the forkserver has imported its preloaded modules
    (seconds on a busy machine). Ctrl-C meanwhile stops the wait at once, and the probe, should it
    start later, holds nothing of the run's. Afterwards pool workers start in milliseconds, so
    starting them is held off from Ctrl-C (``run_local``) without delaying the stop."""
    from multiprocessing import forkserver

    pid = getattr(forkserver._forkserver, "_forkserver_pid", None)
    if pid in _READY:
        return
    probe = ctx.Process(target=_noop, daemon=True)
    probe.start()
    probe.join()
    _READY.add(pid)


def _pool(workers: int, batches: Any = None) -> ProcessPoolExecutor:
    """A pool of forkserver workers; with ``batches`` (a queue of the same context) each worker sends
    the records of every batch it finishes through it (``worker.report_batches``)."""
    ctx = forkserver_context()
    if batches is None:
        return ProcessPoolExecutor(max_workers=workers, mp_context=ctx)
    return ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=report_batches,
                               initargs=(batches,))


class _Delivered:
    """Records handed to the caller once each: from the batch queue as batches finish, or from a chunk's
    result when it comes back first (a chunk's result holds every record its batches sent)."""

    def __init__(self, batches: Any) -> None:
        self.batches, self.cases = batches, set()

    def new(self, records: list[CaseRecord]) -> list[CaseRecord]:
        fresh = [r for r in records if r.case not in self.cases]
        self.cases.update(r.case for r in fresh)
        return fresh

    def drain(self) -> list[CaseRecord]:
        """Every batch already in the queue, without waiting for more."""
        out: list[CaseRecord] = []
        while not self.batches.empty():
            out.extend(self.new(self.batches.get()))
        return out


def stop_pool(pool: ProcessPoolExecutor) -> None:
    """Stop a pool now (Ctrl-C, or the caller stopped reading): cancel what is queued, end the workers.

    ``shutdown(wait=True)`` would wait for every running chunk; the workers are terminated instead
    (their case files are written by rename, so a stopped worker leaves whole files and at most a
    temporary file, which the run removes). A second Ctrl-C meanwhile is ignored, so the workers
    are never left running. Python 3.14's ``terminate_workers`` does the same."""
    from ..interrupts import ignoring_interrupts

    with ignoring_interrupts():
        processes = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            if process.is_alive():
                process.terminate()
        for process in processes:
            process.join(STOP_GRACE_S)
            if process.is_alive():
                process.kill()
                process.join(STOP_GRACE_S)


class _RunPool:
    """A run's pool and its batch queue: started when a study first needs workers, kept for the next
    study, ended (``stop``) when a crash broke it or Ctrl-C stopped it, so the next study starts a new one.

    The queue is shared by the studies: a study that ends normally has read every batch from it
    (a worker sends a chunk's batches before the chunk's result, ``worker.run_chunk``), and one that
    ends otherwise ends the pool and the queue with it, so no batch of one study reaches the next."""

    def __init__(self) -> None:
        self.pool: ProcessPoolExecutor | None = None
        self.batches: Any = None
        self.workers = 0

    def get(self, workers: int) -> tuple[ProcessPoolExecutor, Any]:
        """The pool of ``workers`` processes (started lazily, one per chunk submitted while none is idle)."""
        global _POOLS_STARTED
        if self.pool is not None and self.workers != workers:
            self.close()
        if self.pool is None:
            # a SimpleQueue: a worker writes each batch before it starts the next (no feeder thread that a
            # crash in the next batch could cut off mid-message)
            self.batches = forkserver_context().SimpleQueue()
            self.pool, self.workers = _pool(workers, self.batches), workers
            _POOLS_STARTED += 1
        return self.pool, self.batches

    def stop(self) -> None:
        """End the pool now (broken, interrupted, or its study stopped early)."""
        if self.pool is not None:
            stop_pool(self.pool)
        self._forget()

    def close(self) -> None:
        """End an idle pool: its workers exit when told, nothing is cut off."""
        if self.pool is not None:
            self.pool.shutdown(wait=True)
        self._forget()

    def _forget(self) -> None:
        if self.batches is not None:
            self.batches.close()
        self.pool, self.batches, self.workers = None, None, 0


_RUN: _RunPool | None = None  # the pool of the run in progress (``one_pool_per_run``)
_POOLS_STARTED = 0  # shared pools started by this process (``pools_started``), for the tests of reuse


def pools_started() -> int:
    """How many local pools of studies (not of retried suspects) this process has started."""
    return _POOLS_STARTED


@contextmanager
def one_pool_per_run() -> Iterator[None]:
    """Within: the studies run by ``run_local`` share one pool, ended on leaving (at once on an error or
    Ctrl-C). Nested uses share the outermost one's pool."""
    global _RUN
    if _RUN is not None:
        yield
        return
    _RUN = run = _RunPool()
    try:
        yield
    except BaseException:
        run.stop()
        raise
    else:
        run.close()
    finally:
        _RUN = None


def run_local(chunks: list[list[CaseTask]], workers: int) -> Iterator[CaseRecord]:
    """Worker processes; a worker that dies (segfault, abort) fails only its own case.

    Records come back batch by batch as the workers finish them (a chunk holds several
    batches of a batchable kind), so the caller's progress follows batches.
    A dying worker breaks the whole pool, and the pool cannot say which task killed it,
    so every case that was still pending is retried alone in a fresh process: the one
    that dies again is recorded as failed, the others complete (cases of batches that had
    come back are done and kept); the broken pool is ended, and the run's next study starts
    another. On Ctrl-C (or when the caller stops reading) the workers are stopped at once
    (``stop_pool``). Within ``one_pool_per_run`` the pool is the run's; outside, this study's.
    """
    if workers <= 1 or len(chunks) <= 1:
        for chunk in chunks:
            for batch in run_batches(chunk):
                yield from batch
        return
    from ..interrupts import deferring_interrupts

    run = _RUN if _RUN is not None else _RunPool()
    own = run is not _RUN
    suspects: list[CaseTask] = []
    try:
        pool, batches = run.get(workers)
        delivered = _Delivered(batches)
        with deferring_interrupts():  # submitting starts the workers: none may start unknown to the pool
            pending = {pool.submit(run_chunk, c): c for c in chunks}
        crashed = False  # after a crash the queue is read no more: the pool's other workers are being killed,
        while pending:   # one of them perhaps mid-write, and its cases not yet delivered are retried alone
            done, _ = wait(pending, timeout=POLL_S, return_when=FIRST_COMPLETED)
            crashed = crashed or any(isinstance(f.exception(), BrokenProcessPool) for f in done)
            if not crashed:
                yield from delivered.drain()
            for fut in done:
                chunk = pending.pop(fut)
                try:
                    records = fut.result()
                except BrokenProcessPool:
                    suspects.extend(t for t in chunk if t.index not in delivered.cases)
                    continue
                yield from delivered.new(records)
        if crashed:
            run.stop()
        else:
            yield from delivered.drain()  # every chunk is back, so every batch is in the queue
            if own:
                run.close()
    except BaseException:  # KeyboardInterrupt, or GeneratorExit when the caller stops
        run.stop()
        raise
    for task in sorted(suspects, key=lambda t: t.index):
        alone = _pool(1)
        try:
            with deferring_interrupts():
                future = alone.submit(run_task, task)
            record = future.result()
        except BrokenProcessPool:
            record = failed_record(task, "worker process died while running this case (crash in native code or abort)")
        except BaseException:
            stop_pool(alone)
            raise
        alone.shutdown(wait=True)
        yield record
