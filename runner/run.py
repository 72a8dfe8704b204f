"""Run validated studies end to end: tasks -> executor -> manifest, provenance, plots."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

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


def run_study(study: Study, root: Path | str, opts: RunOptions, local_copy: Path | None = None) -> StudySummary:
    """Run a study into ``root/<name>`` holding the folder's lock (a second run into it waits).

    ``root`` is a local folder or an object store URL (``runner.locations``). For a URL the
    plots are drawn in a local copy of the study under ``local_copy`` (none without it)."""
    store = open_store(root, study.name)
    lock = store.lock(on_wait=_say)
    try:
        return _run_locked(study, store, opts, local_copy)
    finally:
        lock.release()


def _run_locked(study: Study, store: StudyStore, opts: RunOptions, local_copy: Path | None) -> StudySummary:
    import time

    start_wall, started = time.perf_counter(), now()
    remote = is_url(store.root)
    store.prepare()
    tasks, params, units = build_tasks(study, store.root, opts.backend)
    with study_progress(study.name, len(tasks), opts.progress) as advance:
        outcome: Outcome = execute(tasks, store, opts, on_record=advance)
    records = _manifest_records(outcome, params, units)
    swept = list(study.points[0]) if study.points and study.points[0] else []
    meta = {"study": study.name, "kind": study.kind, "title": study.spec.title, "source": study.spec.source,
            "swept": swept, "points": study.points, "reference": study.spec.reference}
    columns = [*MANIFEST_COLUMNS, *dict.fromkeys(k for p in params for k in p)]  # for a manifest without rows
    store.write_manifest(records, units, meta, columns, types={**column_types(study.cases), **_list_types(study)})
    store.write_json(UNITS_NAME, store.units())

    def write_provenance() -> None:
        store.write_json("provenance.json", provenance(study.path, study.content_hash, started, now(), {
            "study": study.name, "kind": study.kind, "overrides": study.overrides, "executor": opts.executor,
            "workers": opts.workers, "backend": opts.backend or "per study file", "cases": len(tasks),
            "cases_run": outcome.ran, "cases_reused": outcome.skipped, "interrupted": outcome.interrupted,
            "store": {"location": str(store.location if remote else Path(store.location).resolve()),
                      "mode": outcome.store_mode, "why": outcome.store_mode_reason},
            **_fmu_checksums(study, opts.backend)}))

    plots: list[Path] = []
    copy = None
    if remote:  # the results are complete in the store; then the local copy, where the plots are drawn
        write_provenance()
        if local_copy is not None and not outcome.interrupted:
            copy, plots = _plots_in_local_copy(study, store, Path(local_copy))
    else:
        if not outcome.interrupted:
            plots = _plots(study, store)
        write_provenance()
    return StudySummary(study.name, store.location, len(tasks), outcome.ok, outcome.failed, outcome.skipped,
                        time.perf_counter() - start_wall, plots, outcome.interrupted,
                        copy.dir if copy is not None else None)


def _plots(study: Study, store: StudyStore) -> list[Path]:
    """The kind's figures, drawn from the stored results; a failed plot is written down, the results stay."""
    from .freshness import plot_if_stale

    try:
        plots = plot_if_stale(study.kind, store)  # redrawn unless code and data are as when last drawn
        store.remove_file("plot_error.json")  # a stale error of an earlier run
        return plots
    except Exception as exc:  # a failed plot must not lose the computed results
        store.write_json("plot_error.json", {"error": f"{type(exc).__name__}: {exc}"})
        return []


def _plots_in_local_copy(study: Study, remote: StudyStore, root: Path) -> tuple[StudyStore, list[Path]]:
    """Copy a URL study into ``root/<name>`` and draw its plots there (holding that folder's lock)."""
    from .object_store import mirror_study

    local = StudyStore(root, remote.name)
    lock = local.lock(on_wait=_say)
    try:
        mirror_study(remote, local)
        return local, _plots(study, local)
    finally:
        lock.release()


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
