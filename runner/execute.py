"""Run a study's cases: in this process, in local worker processes, or on Dask.

Workers receive plain data (the kind name, the case as JSON, the output folder and the
case key), never live objects; each worker validates the case again, runs it, writes
its own Parquet file and returns a small status record. The parent collects records
and writes the manifest. A case whose file exists with a matching key is skipped.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
import traceback
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator

from .backends.base import CaseTimeout, DivergenceError, time_limit
from .provenance import code_checksum
from .store import StudyStore

SKIP_FIELDS = {"name", "kind", "title", "source", "notes", "reference", "sweep"}


@dataclass(frozen=True)
class CaseTask:
    """Everything a worker needs for one case, as plain data."""

    kind: str
    index: int
    case: dict[str, Any]
    root: str
    study: str
    key: str
    backend: str | None = None
    fault: str | None = None  # test-only fault injection, read from CJOINT_FAULT_INJECT by the parent


@dataclass
class RunOptions:
    executor: str = "local"  # local | dask
    workers: int | None = None
    scheduler: str | None = None
    force: bool = False
    backend: str | None = None
    progress: bool = True


@dataclass
class Outcome:
    records: list[dict[str, Any]] = field(default_factory=list)
    ran: int = 0
    skipped: int = 0
    interrupted: bool = False

    @property
    def failed(self) -> int:
        return sum(1 for r in self.records if r["status"] != "ok")


def case_key(kind: str, case_json: dict[str, Any], backend: str | None, inputs: str | None = None) -> str:
    """Identity of a case's result: its parameters, the kind, the backend, the code checksum and the
    digest of the input files it reads."""
    body = {k: v for k, v in case_json.items() if k not in SKIP_FIELDS}
    text = json.dumps({"kind": kind, "case": body, "backend": backend, "code": code_checksum(), "inputs": inputs},
                      sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def run_task(task: CaseTask) -> dict[str, Any]:
    """Run one case and write its file; never raises for a failing case (returns its record)."""
    return run_chunk([task])[0]


BATCH = 32  # cases a batchable kind advances together: past ~100 a batch's series outgrow the caches


def run_chunk(tasks: list[CaseTask]) -> list[dict[str, Any]]:
    """Run a chunk of one study's cases, batch by batch, each batch's files written before the next.

    The chunk is the unit of scheduling (large, so the scheduler handles few tasks); the batch
    is the unit of computing (small, so a worker's memory and cache footprint stay bounded):
    measured per case, batches of 250 cost ~20 % more than batches of 8-64.
    """
    records: list[dict[str, Any]] = []
    for start in range(0, len(tasks), BATCH):
        records.extend(_run_batch(tasks[start:start + BATCH]))
    return records


def _run_batch(tasks: list[CaseTask]) -> list[dict[str, Any]]:
    """Run cases of one study together (a batchable kind advances them as one batch).

    Each case still gets its own file and record; a failure is attributed to its case.
    """
    from .kinds import get_kind

    start = time.perf_counter()
    results: list[Any] = []
    try:
        for task in tasks:
            _inject_fault(task)
        kind = get_kind(tasks[0].kind)
        cases = [kind.Study.model_validate(t.case) for t in tasks]
        limits = [getattr(getattr(c, "simulation", None), "case_time_limit", None) for c in cases]
        limit = None if any(lim is None for lim in limits) else sum(limits)
        with time_limit(limit):
            results = kind.run_batch(cases, tasks[0].backend) if len(cases) > 1 else [_run_one(kind, cases[0], tasks[0])]
    except Exception as exc:
        if len(tasks) > 1:  # attribute the failure: run each case on its own
            return [_run_batch([t])[0] for t in tasks]
        results = [exc]
    per_case = (time.perf_counter() - start) / len(tasks)
    return [_finish(task, result, per_case) for task, result in zip(tasks, results)]


def _run_one(kind, case, task: CaseTask):
    try:
        return kind.run_case(case, task.backend)
    except Exception as exc:
        return exc


def _finish(task: CaseTask, result: Any, wall: float) -> dict[str, Any]:
    """Write a case's file and make its record (or record its failure)."""
    record: dict[str, Any] = {"case": task.index, "key": task.key, "status": "ok", "error": "",
                              "wall_time_s": wall, "scalars": {}, "scalar_units": {}}
    try:
        if isinstance(result, Exception):
            raise result
        store = StudyStore(Path(task.root), task.study)
        meta = {"case": task.index, "key": task.key, "study": task.study, "kind": task.kind,
                "scalars": result.scalars, "scalar_units": result.scalar_units}
        traj = result.trajectory
        if traj is not None:
            store.write_case(task.index, traj.time, traj.columns, traj.units, meta)
        else:
            store.write_case(task.index, None, {}, {}, meta)
        record["scalars"], record["scalar_units"] = result.scalars, result.scalar_units
    except Exception as exc:  # a failing case is data, not a crash of the sweep
        record["status"] = "failed"
        record["error"] = f"{type(exc).__name__}: {exc}"
        if not _is_expected(exc):
            record["error"] += "\n" + "".join(traceback.format_exception(exc, limit=4))
    return record


def _is_expected(exc: Exception) -> bool:
    from fmu_src.model import ModelParameterError

    return isinstance(exc, (DivergenceError, CaseTimeout, ModelParameterError))


FAULT_ENV = "CJOINT_FAULT_INJECT"


def _inject_fault(task: CaseTask) -> None:
    """Fault injection for tests of the executor: CJOINT_FAULT_INJECT="abort:<study>:<case>[,...]"
    makes that case's worker process die with SIGABRT, "raise:<study>:<case>" makes it raise.
    The parent reads the variable and ships it in the task, as workers may predate it."""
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


def cached_record(store: StudyStore, task: CaseTask) -> dict[str, Any] | None:
    meta = store.case_meta(task.index)
    if not meta or meta.get("key") != task.key:
        return None
    return {"case": task.index, "key": task.key, "status": "ok", "error": "", "wall_time_s": 0.0,
            "scalars": meta.get("scalars", {}), "scalar_units": meta.get("scalar_units", {}), "cached": True}


def _failed(task: CaseTask, reason: str) -> dict[str, Any]:
    return {"case": task.index, "key": task.key, "status": "failed", "error": reason,
            "wall_time_s": float("nan"), "scalars": {}, "scalar_units": {}}


def forkserver_context():
    """multiprocessing's forkserver, preloaded with the runner and every kind: workers of the local
    pool and of the runner's Dask LocalCluster fork from it ready to run (no fork of a threaded
    parent; imports paid once per process, not once per worker and study)."""
    import multiprocessing as mp

    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload(["runner.execute", "runner.kinds._preload"])
    return ctx


def _pool(workers: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(max_workers=workers, mp_context=forkserver_context())


MAX_CHUNK = 256  # cases per chunk: bounds the work lost when a worker dies and the wait for progress
GUIDED_SHARE = 4  # a chunk takes 1/(GUIDED_SHARE x workers) of the cases still to hand out
TAIL_CHUNKS = 64  # the smallest chunk: 1/TAIL_CHUNKS of a worker's share


def chunked(tasks: list[CaseTask], workers: int, batchable: bool) -> list[list[CaseTask]]:
    """Split tasks into chunks: one case each, or for batchable kinds guided chunks.

    Guided self-scheduling: each chunk is a fixed share of what remains, so the first chunks
    are large (big batches, few tasks for the scheduler) and the last ones small, so that
    the workers finish together (the idle tail is at most one small chunk) while progress
    and resumability keep a fine grain at the end. Both executors take chunks in order.
    """
    if not batchable or len(tasks) <= 1:
        return [[t] for t in tasks]
    share = GUIDED_SHARE * max(1, workers)
    smallest = max(1, len(tasks) // (TAIL_CHUNKS * max(1, workers)))
    chunks, start = [], 0
    while start < len(tasks):
        size = min(MAX_CHUNK, max(smallest, -(-(len(tasks) - start) // share)))
        chunks.append(tasks[start:start + size])
        start += size
    return chunks


def _local(chunks: list[list[CaseTask]], workers: int) -> Iterator[dict[str, Any]]:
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
                yield _failed(task, "worker process died while running this case (crash in native code or abort)")


#: Dask settings for the LocalCluster the runner starts (a user's --scheduler keeps its own). Its
#: dashboard is off, so the workers' statistical profiler (a stack sample every 10 ms) and the
#: system monitors (every 500 ms) feed nothing; the event-loop tick (a blocked-loop diagnostic,
#: every 20 ms in each server), the nannies' memory checks (100 ms) and work stealing (queued root
#: tasks go to whichever worker is free anyway) are slowed or off. With as many workers as cores
#: the parent process and the workers' helper threads take their CPU from the workers: idle, these
#: settings cut it from ~3 % of a core in the parent and ~2 % per worker to under 1 % each
#: (benchmarks/bench_dask.py and BENCHMARKS.md for the effect on a sweep). The workers fork from
#: the runner's preloaded forkserver instead of spawning: they start in ~0.1 s, and a case costs
#: ~6 % less CPU in them than in a spawned worker that imports the runner once it is running
#: (measured, not explained: BENCHMARKS.md (b)).
QUIET_LOCAL_CLUSTER = {"distributed.worker.multiprocessing-method": "forkserver",
                       "distributed.worker.profile.enabled": False,
                       "distributed.admin.system-monitor.interval": "2s",
                       "distributed.admin.tick.interval": "1s",
                       "distributed.worker.memory.monitor-interval": "1s",
                       "distributed.scheduler.work-stealing": False}


def start_local_cluster(workers: int):
    """A Dask LocalCluster of ``workers`` single-threaded worker processes, configured quietly."""
    import dask
    from dask.distributed import LocalCluster

    forkserver_context()  # the nannies start their workers from it (QUIET_LOCAL_CLUSTER's method)
    with dask.config.set(QUIET_LOCAL_CLUSTER):  # read when the servers start; nannies pass it on
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)


def _dask(chunks: list[list[CaseTask]], workers: int, scheduler: str | None) -> Iterator[dict[str, Any]]:
    try:
        from dask.distributed import Client, as_completed
    except ImportError:
        raise RuntimeError("the dask executor needs the [dask] extra: pip install 'compliant-joint[dask]'") from None
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        cluster = start_local_cluster(workers)
        client = Client(cluster)
    try:
        futures = client.map(run_chunk, chunks, pure=False)
        index = {f.key: c for f, c in zip(futures, chunks)}
        for fut in as_completed(futures):
            try:
                yield from fut.result()
            except Exception as exc:  # includes a worker killed mid-task (KilledWorker)
                for task in index[fut.key]:
                    yield _failed(task, f"dask task failed: {type(exc).__name__}: {exc}")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


EXECUTORS: dict[str, Callable[..., Iterator[dict[str, Any]]]] = {
    "local": lambda tasks, opts: _local(tasks, opts.workers or os.cpu_count() or 1),
    "dask": lambda tasks, opts: _dask(tasks, opts.workers or os.cpu_count() or 1, opts.scheduler),
}


def execute(tasks: list[CaseTask], store: StudyStore, opts: RunOptions,
            on_record: Callable[[dict[str, Any]], None] | None = None) -> Outcome:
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
    from .kinds import get_kind

    workers = opts.workers or os.cpu_count() or 1
    chunks = chunked(todo, workers, bool(todo) and get_kind(todo[0].kind).batchable)
    try:
        for record in EXECUTORS[opts.executor](chunks, opts):
            record.setdefault("cached", False)
            outcome.records.append(record)
            outcome.ran += 1
            if on_record:
                on_record(record)
    except KeyboardInterrupt:
        outcome.interrupted = True
    return outcome
