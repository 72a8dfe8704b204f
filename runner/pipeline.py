"""The studies of one `cjoint run` computed at once on the run's local pool, finished in their order.

Studies used to run one after another: a study of one to three cases left a worker idle, one of
a single chunk ran in the main process while both workers idled, and a study's manifest and
provenance were written while the pool waited. Here the run's ``PoolScheduler`` owns the pool
and its batch queue: the current study (the "head") hands out its chunks first, and as soon as
the pool has a free slot the next study is opened (its folder locked and prepared, its reused
cases found: ``run.open_study``, ``plan_execution``) and its chunks submitted, up to
``LOOK_AHEAD`` studies past the head. Each batch's records go to its own study. The studies are
finished (folder settled, manifest, units, provenance) and handed to the drawing in their order,
while the workers compute the later ones; so the progress output and the summary lines keep the
studies' order, and each study's results are those of a run of it alone (the same chunks and
batches, computed by the same worker code).

What holds as for one study at a time:

- a study's folder is locked before any of its cases is submitted, and stays locked until its
  drawing is written (the ``Pending`` takes the lock); a folder another run holds is not waited for
  ahead of time: it is tried again, and waited for (saying so) when its study is the head;
- a study that cannot be opened ahead (any error) is opened at its turn, where its error stops the
  run as it did: the studies before it are finished and drawn, the cases of those after it that
  already ran stay in their folders for the next run to reuse;
- a worker crash fails only its own case (``PoolScheduler``: the cases of every study then out are
  retried alone), the other studies go on;
- Ctrl-C stops the workers at once; the head and every study opened after it are finished as
  interrupted with the cases they got (manifest and provenance say so), no temporary file stays.

Only the local executor with more than one worker overlaps studies; on Dask, with one worker, or for
one study, ``compute_study`` runs each study on its own (nothing to overlap, or Dask schedules it).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Iterator

from .execution import Outcome, Plan, RunOptions, plan_execution, settle_execution
from .execution.local_pool import Job, PoolScheduler
from .progress import study_progress
from .run import OpenStudy, StudyBusy, compute_study, open_study
from .study import Study

if TYPE_CHECKING:
    from .drawing import Pending

LOOK_AHEAD = 8  # studies past the head that may be open at once (each holds its folder's lock and its plan)


def compute_studies(studies: list[Study], root: Path | str, opts: RunOptions, local_copy: Path | None = None,
                    reference: Path | None = None) -> Iterator["Pending"]:
    """Each study's compute phase (``run.compute_study``), in order; overlapped on one pool where that helps.
    Close the iterator (``contextlib.closing``) if it is not read to its end: that stops the workers and
    releases the studies opened ahead."""
    if opts.executor != "local" or (opts.workers or 1) <= 1 or len(studies) <= 1:
        for study in studies:
            yield compute_study(study, root, opts, local_copy, reference)
        return
    yield from _Pipeline(studies, root, opts, local_copy, reference).run()


@dataclass
class _Entry:
    study: Study
    opened: OpenStudy | None = None
    plan: Plan | None = None
    job: Job | None = None
    deferred: bool = False  # could not be opened ahead (an error): opened at its turn, where the error shows
    finished: bool = False  # handed over as a Pending (which holds its locks now)


class _Pipeline:
    def __init__(self, studies: list[Study], root: Path | str, opts: RunOptions, local_copy: Path | None,
                 reference: Path | None) -> None:
        self.entries = [_Entry(s) for s in studies]
        self.root, self.opts, self.local_copy, self.reference = root, opts, local_copy, reference
        self.scheduler = PoolScheduler(opts.workers or 1)
        self.head = 0  # the study being computed and finished
        self.ahead = 1  # the next study look-ahead may open

    def run(self) -> Iterator["Pending"]:
        complete = False
        try:
            for self.head, entry in enumerate(self.entries):
                pending = self._compute(entry)
                yield pending
                if pending.summary.interrupted:
                    yield from self._interrupted_after_head()
                    break
            complete = True
        finally:
            if complete:
                self.scheduler.close()
            else:  # an error, Ctrl-C outside a study's cases, or the reader stopped
                self._abandon()

    # -- one study ---------------------------------------------------------------------------
    def _compute(self, entry: _Entry) -> "Pending":
        if entry.opened is None:
            self._open(entry, wait=True)  # a busy folder is waited for (saying so); an error stops the run here
        self.ahead = max(self.ahead, self.head + 1)
        opened, plan, job = entry.opened, entry.plan, entry.job
        assert opened is not None and plan is not None and job is not None
        outcome = plan.outcome
        became_head = time.perf_counter()
        with study_progress(opened.study.name, len(opened.tasks), self.opts.progress) as advance:
            for cached in outcome.records:
                advance(cached)
            try:
                for record in self.scheduler.records(job, idle=self._look_ahead):
                    outcome.add(record)
                    advance(record)
            except KeyboardInterrupt:
                self.scheduler.stop()
                outcome.interrupted = True
        if job.finished_at is not None and job.finished_at < became_head:
            opened.waited_s = became_head - job.finished_at  # its cases were done before the earlier study was
        return self._finish(entry, outcome)

    def _finish(self, entry: _Entry, outcome: Outcome) -> "Pending":
        opened = entry.opened
        assert opened is not None
        with opened.releasing_on_error():
            settle_execution(outcome, opened.store)
        pending = opened.finish(outcome, self.opts, self.local_copy, self.reference)
        entry.finished = True
        return pending

    def _open(self, entry: _Entry, wait: bool) -> None:
        opened = open_study(entry.study, self.root, self.opts, wait=wait)
        with opened.releasing_on_error():
            plan = plan_execution(opened.tasks, opened.store, self.opts)
        entry.opened, entry.plan, entry.job = opened, plan, self.scheduler.add(plan.chunks)

    def _look_ahead(self) -> None:
        """While the pool has a free slot: open the next study and add its chunks (a busy folder: tried again
        at the next free slot; an error: left for the study's turn)."""
        while self.scheduler.hungry() and self.ahead < len(self.entries) and self.ahead - self.head <= LOOK_AHEAD:
            entry = self.entries[self.ahead]
            if entry.opened is None and not entry.deferred:
                try:
                    self._open(entry, wait=False)
                except StudyBusy:
                    return
                except Exception:  # noqa: BLE001 - raised again when the study is the head, after the earlier ones
                    entry.deferred = True
            self.ahead += 1

    # -- stopping ------------------------------------------------------------------------------
    def _interrupted_after_head(self) -> Iterator["Pending"]:
        """After Ctrl-C (the workers stopped): the studies opened after the head, each finished as interrupted
        with the cases it got, in order."""
        for entry in self.entries[self.head + 1:]:
            if entry.opened is None or entry.finished:
                continue
            assert entry.plan is not None and entry.job is not None
            outcome = entry.plan.outcome
            outcome.interrupted = True
            with study_progress(entry.study.name, len(entry.opened.tasks), False) as count:  # counted, not shown
                for record in outcome.records:
                    count(record)
                for record in entry.job.take():
                    outcome.add(record)
                    count(record)
            yield self._finish(entry, outcome)

    def _abandon(self) -> None:
        """The run stops without finishing its open studies: the workers are stopped first (none may write
        on), then each open study's temporaries are removed and its lock released; the cases that ran stay
        in its folder, whole, for the next run to reuse."""
        from .interrupts import ignoring_interrupts

        with ignoring_interrupts():
            self.scheduler.stop()
            for entry in self.entries:
                if entry.opened is not None and not entry.finished:
                    try:
                        entry.opened.store.remove_dead_temporaries()
                    except OSError:
                        pass
                    entry.opened.release()
