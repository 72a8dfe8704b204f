"""What runs inside a worker: a chunk of one study's cases, batch by batch, each batch's file written.

A failing case is data, not a crash of the sweep: it comes back as a ``CaseRecord`` with
status "failed" and the error text. The parent collects the records and writes the manifest.
"""

from __future__ import annotations

import time
import traceback
from typing import Any, Iterator

from ..backends.base import CaseTimeout, DivergenceError, time_limit
from ..store import CaseOutput, open_store
from .chunks import BATCH, batch_cases  # noqa: F401  (BATCH: the least batch, read by tests and docs)
from .faults import inject_fault
from .records import CaseRecord
from .tasks import CaseTask


def run_task(task: CaseTask) -> CaseRecord:
    """Run one case and write its file; never raises for a failing case (returns its record)."""
    return run_chunk([task])[0]


def run_chunk(tasks: list[CaseTask], tag: int | None = None) -> list[CaseRecord]:
    """Run a chunk of one study's cases, batch by batch, each batch's file written before the next.

    The chunk is the unit of scheduling (large, so the scheduler handles few tasks); the batch
    is the unit of computing (small, so a worker's memory and cache footprint stay bounded):
    its size follows the cases' work (``chunks.batch_cases``). In a local pool
    worker each batch's records are also sent to the parent as soon as the batch is done
    (``report_batches``) as ``(tag, records)``, so progress follows batches, not chunks, and the
    parent, whose pool runs the chunks of several studies at once, knows whose they are.
    """
    records: list[CaseRecord] = []
    for batch in run_batches(tasks):
        records.extend(batch)
        if _batch_queue is not None:
            _batch_queue.put((tag, batch))
    return records


def run_batches(tasks: list[CaseTask]) -> Iterator[list[CaseRecord]]:
    """A chunk's records, batch by batch, each list as soon as its batch's file is written."""
    size = batch_cases(tasks)
    for start in range(0, len(tasks), size):
        yield _run_batch(tasks[start:start + size])


_batch_queue: Any = None  # the local pool's queue of finished batches, in its workers (``report_batches``)


def report_batches(queue: Any) -> None:
    """Pool worker initializer: send each finished batch's records (with its chunk's tag) through ``queue``."""
    global _batch_queue
    _batch_queue = queue


def _run_batch(tasks: list[CaseTask]) -> list[CaseRecord]:
    """Run cases of one study together (a batchable kind advances them as one batch) and write
    them as one batch file; a failure is attributed to its case (the others are still written)."""
    done = _compute_batch(tasks)
    _write_batch(tasks, done)
    return [record for record, _ in done]


def _compute_batch(tasks: list[CaseTask]) -> list[tuple[CaseRecord, CaseOutput | None]]:
    from ..kinds import get_kind

    start = time.perf_counter()
    results: list[Any] = []
    try:
        for task in tasks:
            inject_fault(task)
        kind = get_kind(tasks[0].kind)
        cases = [kind.Study.model_validate(t.case) for t in tasks]
        limits = [getattr(c, "case_time_limit", None) for c in cases]  # StudyBase: the study's or the default
        limit = None if any(lim is None for lim in limits) else sum(limits)
        with time_limit(limit):
            results = kind.run_batch(cases, tasks[0].backend) if len(cases) > 1 else [_run_one(kind, cases[0], tasks[0])]
    except Exception as exc:
        if len(tasks) > 1:  # attribute the failure: run each case on its own
            return [_compute_batch([t])[0] for t in tasks]
        results = [exc]
    per_case = (time.perf_counter() - start) / len(tasks)
    return [_finish(task, result, per_case) for task, result in zip(tasks, results)]


def _write_batch(tasks: list[CaseTask], done: list[tuple[CaseRecord, CaseOutput | None]]) -> None:
    """Write the batch's successful cases as one file; if that fails, each of them fails with the reason."""
    ok = [(record, output) for record, output in done if output is not None]
    if not ok:
        return
    try:
        name = open_store(tasks[0].root, tasks[0].study).write_batch([o for _, o in ok], tasks[0].generation)
    except Exception as exc:  # a full disk, a store that refuses the write: the cases failed, the sweep goes on
        for record, _ in ok:
            _fail(record, exc)
        return
    for record, _ in ok:
        record.file = name


def _run_one(kind, case, task: CaseTask):
    try:
        return kind.run_case(case, task.backend)
    except Exception as exc:
        return exc


def _finish(task: CaseTask, result: Any, wall: float) -> tuple[CaseRecord, CaseOutput | None]:
    """A case's record and the columns to store (None when it failed)."""
    record = CaseRecord(task.index, key=task.key, wall_time_s=wall, backend=ran_on(task))
    try:
        if isinstance(result, Exception):
            raise result
        meta = {"case": task.index, "key": task.key, "study": task.study, "kind": task.kind,
                "scalars": result.scalars, "scalar_units": result.scalar_units}
        traj = result.trajectory
        columns, units = ({}, {}) if traj is None else (dict(traj.columns), dict(traj.units))
        if traj is not None and traj.time is not None:  # a time series: time first
            columns, units = {"time": traj.time, **columns}, {"time": "s", **units}
        output = CaseOutput(task.index, columns, units, meta)
        from ..case_batches import case_table, plain_columns

        if not plain_columns(output):
            case_table(output)  # a column Arrow cannot store fails this case, not its batch
        record.scalars, record.scalar_units = result.scalars, result.scalar_units
        return record, output
    except Exception as exc:  # a failing case is data, not a crash of the sweep
        _fail(record, exc)
        return record, None


def _fail(record: CaseRecord, exc: Exception) -> None:
    record.status = "failed"
    record.error = f"{type(exc).__name__}: {exc}"
    if not _is_expected(exc):
        record.error += "\n" + "".join(traceback.format_exception(exc, limit=4))


def _is_expected(exc: Exception) -> bool:
    from fmu_src.model import ModelParameterError

    return isinstance(exc, (DivergenceError, CaseTimeout, ModelParameterError))


def reused_record(task: CaseTask, meta: dict[str, Any] | None) -> CaseRecord | None:
    """The record of a case reused, not run, from its stored copy's verified metadata
    (``StudyStore.verified_metas``: this task's key, an intact content), or None."""
    if not meta:
        return None
    return CaseRecord(task.index, key=task.key, wall_time_s=0.0, cached=True, backend=ran_on(task),
                      scalars=meta.get("scalars", {}), scalar_units=meta.get("scalar_units", {}),
                      file=meta.get("stored_in", ""))


def failed_record(task: CaseTask, reason: str) -> CaseRecord:
    """The record of a case whose worker did not come back (it died, or Dask lost the task)."""
    return CaseRecord(task.index, status="failed", error=reason, key=task.key, backend=ran_on(task))


def ran_on(task: CaseTask) -> str:
    """The backend a case runs on: the run's --backend, else its study's simulation.backend, else native."""
    simulation = task.case.get("simulation") if isinstance(task.case, dict) else None
    return task.backend or (simulation or {}).get("backend") or "native"
