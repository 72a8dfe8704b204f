"""Run validated studies end to end: tasks -> executor -> manifest, provenance (the compute phase), then plots
and reports (the drawing phase, ``runner.drawing``)."""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterator

import os

from .execution import FAULT_ENV, CaseTask, Outcome, RunOptions, case_key, execute
from .execution.records import MANIFEST_COLUMNS, MANIFEST_UNITS
from .progress import study_progress
from .provenance import fmu_provenance, now, provenance
from .locations import is_url
from .store import StudyStore, open_store
from .study import Study
from .frames import UNITS_NAME
from .study.flatten import column_types, flatten

if TYPE_CHECKING:
    from .drawing import Pending


@dataclass
class StudySummary:
    name: str
    folder: Path | str  # the study folder, or its URL in an object store
    cases: int
    ok: int
    failed: int
    skipped: int
    wall_time_s: float
    plots: list[Path]
    interrupted: bool = False
    local_copy: Path | None = None  # a URL run's local copy of the study, where its plots are
    verdicts: Any = None  # the study's StudyVerdicts when its report was written with it (``run_study(reference=)``)

    def line(self) -> str:
        state = "INTERRUPTED" if self.interrupted else ("ok" if self.failed == 0 else "FAILED CASES")
        extra = f", {self.skipped} reused" if self.skipped else ""
        return (f"{self.name}: {self.ok}/{self.cases} cases ok, {self.failed} failed{extra}, "
                f"{self.wall_time_s:.1f} s -> {self.folder} [{state}]")


def build_tasks(study: Study, root: Path | str, backend: str | None) -> tuple[list[CaseTask], list[dict], dict[str, str]]:
    from .kinds import get_kind

    kind = get_kind(study.kind)
    tasks, params, units = [], [], {}
    for index, case in enumerate(study.cases):
        case_json = case.model_dump(mode="json")
        values, case_units = flatten(case)
        units.update(case_units)
        params.append(values)
        tasks.append(CaseTask(study.kind, index, case_json, str(root), study.name,
                              case_key(study.kind, case_json, backend, kind.input_digest(case)), backend,
                              os.environ.get(FAULT_ENV)))
    return tasks, params, units


def _say(message: str) -> None:
    import sys

    print(message, file=sys.stderr, flush=True)


def run_study(study: Study, root: Path | str, opts: RunOptions, local_copy: Path | None = None,
              reference: Path | None = None) -> StudySummary:
    """Run a study into ``root/<name>`` holding the folder's lock (a second run into it waits): its cases,
    then its figures and, with ``reference`` (the claims folder), its report and verdicts, all here.

    ``root`` is a local folder or an object store URL (``runner.locations``). For a URL the
    plots are drawn in a local copy of the study under ``local_copy`` (none without it).
    ``cjoint run`` computes the next study while this one is drawn (``compute_study``, ``runner.drawing``)."""
    from .drawing import Drawings, finish

    with Drawings() as drawings:
        drawings.add(compute_study(study, root, opts, local_copy, reference))
        return finish(next(drawings.finished(wait=True)))


def compute_study(study: Study, root: Path | str, opts: RunOptions, local_copy: Path | None = None,
                  reference: Path | None = None) -> "Pending":
    """A study's compute phase: its cases, manifest, units and provenance, written under the folder's lock,
    which the returned ``Pending`` keeps for the drawing (``runner.drawing.Drawings`` draws it, then releases).

    For a URL root the study is then copied into ``local_copy`` (under that folder's lock too), where it is
    drawn; without ``local_copy``, or when the run was interrupted, nothing is to be drawn (``job`` None).
    ``runner.pipeline`` does the same for several studies at once on one pool."""
    opened = open_study(study, root, opts)
    with opened.releasing_on_error():
        with study_progress(study.name, len(opened.tasks), opts.progress) as advance:
            outcome: Outcome = execute(opened.tasks, opened.store, opts, on_record=advance)
        return opened.finish(outcome, opts, local_copy, reference)


class StudyBusy(Exception):
    """``open_study(wait=False)``: another run holds the study's folder."""


@dataclass
class OpenStudy:
    """A study whose folder is locked and prepared and whose tasks are built: what its compute phase
    holds between its start and its manifest (``finish``)."""

    study: Study
    store: StudyStore
    locks: list[Any]
    tasks: list[CaseTask]
    params: list[dict]
    units: dict[str, str]
    started: str  # when it was opened (provenance)
    start_wall: float
    waited_s: float = 0.0  # time its results waited for an earlier study of the run: not the study's own

    @contextmanager
    def releasing_on_error(self) -> Iterator[None]:
        """Within: an error (or Ctrl-C) releases the study's locks (a ``Pending`` holds them otherwise)."""
        try:
            yield
        except BaseException:
            self.release()
            raise

    def release(self) -> None:
        locks, self.locks = self.locks, []
        for lock in reversed(locks):
            lock.release()

    def finish(self, outcome: Outcome, opts: RunOptions, local_copy: Path | None = None,
               reference: Path | None = None) -> "Pending":
        """Manifest, units and provenance of the cases in ``outcome`` (the folder settled), then the drawing's
        job; the returned ``Pending`` holds the locks."""
        from .drawing import DRAW_FAULT_ENV, DrawJob, Pending

        with self.releasing_on_error():
            summary = self._write_results(outcome, opts)
            job = None
            if not outcome.interrupted:
                fault = os.environ.get(DRAW_FAULT_ENV)
                ref = None if reference is None else str(reference)
                store = self.store
                if not is_url(store.root):
                    job = DrawJob(self.study.kind, str(store.root), self.study.name, ref, fault)
                elif local_copy is not None:
                    copy = _local_copy(store, Path(local_copy), self.locks)
                    summary.local_copy = copy.dir
                    job = DrawJob(self.study.kind, str(copy.root), self.study.name, ref, fault)
        locks, self.locks = self.locks, []
        return Pending(summary, locks, job)

    def _write_results(self, outcome: Outcome, opts: RunOptions) -> StudySummary:
        import time

        study, store, params, units = self.study, self.store, self.params, self.units
        remote = is_url(store.root)
        records = _manifest_records(outcome, params, units)
        swept = list(study.points[0]) if study.points and study.points[0] else []
        meta = {"study": study.name, "kind": study.kind, "title": study.spec.title, "source": study.spec.source,
                "swept": swept, "points": study.points, "reference": study.spec.reference}
        columns = [*MANIFEST_COLUMNS, *dict.fromkeys(k for p in params for k in p)]  # for a manifest without rows
        store.write_manifest(records, units, meta, columns, types={**column_types(study.cases), **_list_types(study)})
        store.write_json(UNITS_NAME, store.units())
        # written before the drawing: the results are complete whatever becomes of it
        store.write_json("provenance.json", provenance(study.path, study.content_hash, self.started, now(), {
            "study": study.name, "kind": study.kind, "overrides": study.overrides, "executor": opts.executor,
            "workers": opts.workers, "backend": opts.backend or "per study file", "cases": len(self.tasks),
            "cases_run": outcome.ran, "cases_reused": outcome.skipped, "interrupted": outcome.interrupted,
            "store": {"location": str(store.location if remote else Path(store.location).resolve()),
                      "mode": outcome.store_mode, "why": outcome.store_mode_reason},
            **_fmu_checksums(study, opts.backend)}))
        wall = time.perf_counter() - self.start_wall - self.waited_s
        return StudySummary(study.name, store.location, len(self.tasks), outcome.ok, outcome.failed,
                            outcome.skipped, wall, [], outcome.interrupted)


def open_study(study: Study, root: Path | str, opts: RunOptions, wait: bool = True) -> OpenStudy:
    """Lock the study's folder (``wait=False``: raise ``StudyBusy`` if another run holds it, without waiting),
    prepare it and build its tasks: from here until its drawing is written no other run writes there."""
    import time

    store = open_store(root, study.name)
    lock = store.lock(on_wait=_say if wait else _busy)
    start_wall, started = time.perf_counter(), now()  # a wait for another run is not the study's time
    opened = OpenStudy(study, store, [lock], [], [], {}, started, start_wall)
    with opened.releasing_on_error():
        store.prepare()
        opened.tasks, opened.params, opened.units = build_tasks(study, store.root, opts.backend)
    return opened


def _busy(message: str) -> None:
    raise StudyBusy(message)


def _local_copy(remote: StudyStore, root: Path, locks: list) -> StudyStore:
    """Copy a URL study into ``root/<name>`` (its plots and report are drawn there), taking that folder's lock
    (appended to ``locks``: held until the drawing is written)."""
    from .object_store import mirror_study

    local = StudyStore(root, remote.name)
    locks.append(local.lock(on_wait=_say))
    mirror_study(remote, local)
    return local


def _list_types(study: Study) -> dict[str, Any]:
    """The Arrow types of the kind's list scalars (``Kind.list_scalars``), for columns whose values are all []."""
    import pyarrow as pa

    from .kinds import get_kind

    return {name: pa.list_(pa.type_for_alias(item)) for name, item in get_kind(study.kind).list_scalars.items()}


def _fmu_checksums(study: Study, backend: str | None) -> dict[str, Any]:
    """The FMUs the study ran on, with the cases on each (``provenance.fmu_provenance``): a case runs on the
    run's --backend, else its own simulation.backend, else native; a backend comparison on all of its backends."""
    used: dict[str, list[int]] = {}
    for i, case in enumerate(study.cases):
        own = backend or getattr(getattr(case, "simulation", None), "backend", None) or "native"
        for name in dict.fromkeys([own, *getattr(case, "backends", ())]):
            used.setdefault(name, []).append(i)
    return fmu_provenance(used)


def _manifest_records(outcome: Outcome, params: list[dict], units: dict[str, str]) -> list[dict[str, Any]]:
    """One row per case that has a record (``CaseRecord.manifest_row``); adds the scalars' units to ``units``."""
    rows = []
    for rec in outcome.records:
        rows.append(rec.manifest_row(params[rec.case]))
        units.update(rec.scalar_units)
    for name, unit in MANIFEST_UNITS.items():
        units.setdefault(name, unit)
    return rows
