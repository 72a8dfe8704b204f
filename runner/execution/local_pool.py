"""The local executor: worker processes forked from a preloaded forkserver; a crash fails one case.

Within ``one_pool_per_run`` (a `cjoint run`, a ``cjoint.run`` call) every study uses one pool,
started on the first study that needs it: a worker's start (its fork, its first imports and
numba kernels loaded) is paid once per run, not once per study, which mattered once most
studies took seconds. The pool never outlives the run, so a run's environment (e.g. the fault
injection of the tests) reaches the workers of that run.
"""

from __future__ import annotations

import time
from collections import deque
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator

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

    The queue is shared by the studies and read by one ``PoolScheduler`` at a time, which routes
    each batch by its chunk's tag (unique per pool, ``tag``). A scheduler whose chunks are all back
    has read every batch from it (a worker sends a chunk's batches before the chunk's result,
    ``worker.run_chunk``), and one that ends otherwise ends the pool and the queue with it."""

    def __init__(self) -> None:
        self.pool: ProcessPoolExecutor | None = None
        self.batches: Any = None
        self.workers = 0
        self.tags = 0  # chunks submitted to this run's pools (``tag``)

    def tag(self) -> int:
        """A new chunk tag: batches in the queue name their chunk by it."""
        self.tags += 1
        return self.tags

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


@dataclass
class Job:
    """One study's chunks on the run's pool: handed out in order; its records, each delivered once, kept
    until its reader takes them (``PoolScheduler.records``)."""

    waiting: deque[list[CaseTask]]  # chunks not yet submitted
    running: int = 0  # chunks submitted and not back
    arrived: deque[CaseRecord] = field(default_factory=deque)  # delivered, not yet taken
    delivered: set[int] = field(default_factory=set)  # the cases delivered (from the queue or a chunk's result)
    suspects: list[CaseTask] = field(default_factory=list)  # cases of chunks a crash broke, to be retried alone
    finished_at: float | None = None  # perf_counter when its last case came back

    @property
    def computing(self) -> bool:
        return bool(self.waiting or self.running or self.suspects)

    def deliver(self, records: list[CaseRecord]) -> None:
        """Hand over the records not delivered yet (a chunk's batches come twice: queue, then its result)."""
        for record in records:
            if record.case not in self.delivered:
                self.delivered.add(record.case)
                self.arrived.append(record)
        self.note_end()

    def note_end(self) -> None:
        if not self.computing and self.finished_at is None:
            self.finished_at = time.perf_counter()

    def take(self) -> list[CaseRecord]:
        taken, self.arrived = list(self.arrived), deque()
        return taken


class PoolScheduler:
    """The chunks of one or more studies (``Job``) on one pool, the batch queue read by it alone and each
    batch's records routed to its study (by the chunk's tag, ``worker.run_chunk``).

    Chunks are submitted in the order of the jobs, then of their chunks, while fewer than
    ``workers + AHEAD`` are out: a later study's chunks start as soon as the earlier studies have
    none left to hand out, and ``hungry`` tells the caller when it may add a job (``runner.pipeline``
    opens the next study then). A worker that dies breaks the whole pool, which cannot say which
    chunk killed it: every case not delivered of the chunks then out (of any study) is retried alone
    in a fresh process (the one that dies again is recorded as failed), the broken pool is ended, and
    the chunks still waiting go to a new one. ``stop`` ends the workers at once (Ctrl-C, an error).
    Within ``one_pool_per_run`` the pool is the run's; outside, the scheduler's own (``close``)."""

    AHEAD = 1  # chunks queued beyond one per worker: a worker that finishes starts the next without the parent

    def __init__(self, workers: int) -> None:
        self.run = _RUN if _RUN is not None else _RunPool()
        self.own = self.run is not _RUN
        self.workers = workers
        self.jobs: list[Job] = []
        self.out: dict[Future, tuple[Job, list[CaseTask]]] = {}  # the chunks submitted to the current pool
        self.tags: dict[int, Job] = {}  # tag -> job of the chunks submitted to the current pool
        self.crashed = False  # the current pool broke: its queue is read no more, its chunks are awaited

    def add(self, chunks: list[list[CaseTask]]) -> Job:
        job = Job(deque(chunks))
        job.note_end()  # nothing to run
        self.jobs.append(job)
        return job

    def hungry(self) -> bool:
        """Whether the pool would have a free slot: fewer chunks out than it takes and none waiting."""
        return len(self.out) < self.workers + self.AHEAD and not any(j.waiting for j in self.jobs)

    def records(self, job: Job, idle: Callable[[], None] | None = None) -> Iterator[CaseRecord]:
        """``job``'s records as they come, until its every case is back; the other jobs' records meanwhile are
        kept in theirs. ``idle`` is called whenever the pool is ``hungry`` (to add the next job)."""
        while True:
            if idle is not None and self.hungry():
                idle()  # also when ``job`` is done: the pool is fed before the caller finishes it
            yield from job.take()
            if not job.computing:
                self.jobs.remove(job)
                return
            self.step()

    def step(self) -> None:
        """Submit what fits, wait up to POLL_S for a chunk to come back, route what arrived; after a crash,
        once every chunk of the broken pool is back: retry its suspects alone."""
        if not self.crashed:
            self._submit()
        if not self.out:
            self._retry_suspects()
            return
        done, _ = wait(self.out, timeout=POLL_S, return_when=FIRST_COMPLETED)
        # after a crash the queue is read no more: the pool's other workers are being killed, one of them
        # perhaps mid-write, and its cases not yet delivered are retried alone
        self.crashed = self.crashed or any(isinstance(f.exception(), BrokenProcessPool) for f in done)
        if not self.crashed:
            self._drain()
        for fut in done:
            job, chunk = self.out.pop(fut)
            job.running -= 1
            try:
                records = fut.result()
            except BrokenProcessPool:
                job.suspects.extend(t for t in chunk if t.index not in job.delivered)
                job.note_end()
                continue
            job.deliver(records)
        if self.crashed and not self.out:
            self._forget_pool(self.run.stop)
            self._retry_suspects()
        elif not self.out:
            self._drain()  # every chunk is back, so every batch is in the queue: none is left for the next reader

    def stop(self) -> None:
        """End the workers now (Ctrl-C, an error, a reader that stopped): what they were running is lost."""
        for job, _ in self.out.values():
            job.running -= 1
        self._forget_pool(self.run.stop)

    def close(self) -> None:
        """The scheduler is done: its own pool ended (the run's stays for the run's next studies)."""
        if self.own:
            self._forget_pool(self.run.close)

    def _forget_pool(self, end: Callable[[], None]) -> None:
        end()
        self.out, self.tags, self.crashed = {}, {}, False

    def _submit(self) -> None:
        from ..interrupts import deferring_interrupts

        while len(self.out) < self.workers + self.AHEAD:
            job = next((j for j in self.jobs if j.waiting), None)
            if job is None:
                return
            pool, _ = self.run.get(self.workers)
            tag = self.run.tag()
            chunk = job.waiting.popleft()
            with deferring_interrupts():  # submitting starts the workers: none may start unknown to the pool
                future = pool.submit(run_chunk, chunk, tag)
            self.out[future], self.tags[tag] = (job, chunk), job
            job.running += 1

    def _drain(self) -> None:
        """Every batch already in the queue, without waiting for more, to its job."""
        batches = self.run.batches
        while batches is not None and not batches.empty():
            tag, records = batches.get()
            job = self.tags.get(tag)
            if job is not None:
                job.deliver(records)

    def _retry_suspects(self) -> None:
        for job in self.jobs:
            job.suspects.sort(key=lambda t: t.index)
            while job.suspects:
                record = run_alone(job.suspects[0])
                job.suspects.pop(0)
                job.deliver([record])


def run_alone(task: CaseTask) -> CaseRecord:
    """One case in a fresh process of its own (a suspect of a crash): its record, failed if that process dies."""
    from ..interrupts import deferring_interrupts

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
    return record


def run_local(chunks: list[list[CaseTask]], workers: int) -> Iterator[CaseRecord]:
    """Worker processes; a worker that dies (segfault, abort) fails only its own case (``PoolScheduler``).

    Records come back batch by batch as the workers finish them (a chunk holds several
    batches of a batchable kind), so the caller's progress follows batches. One worker, or one
    chunk, runs here in this process (a pool would only add its start). On Ctrl-C (or when the
    caller stops reading) the workers are stopped at once (``stop_pool``). Within
    ``one_pool_per_run`` the pool is the run's; outside, this study's.
    """
    if workers <= 1 or len(chunks) <= 1:
        for chunk in chunks:
            for batch in run_batches(chunk):
                yield from batch
        return
    scheduler = PoolScheduler(workers)
    try:
        yield from scheduler.records(scheduler.add(chunks))
    except BaseException:  # KeyboardInterrupt, or GeneratorExit when the caller stops
        scheduler.stop()
        raise
    scheduler.close()
