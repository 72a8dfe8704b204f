"""A study's drawing phase: its figures and, when the run writes reports, its report.html and verdicts.json.

A run computes a study (cases, manifest, units, provenance: ``runner.run.compute_study``) and
then draws it. Drawing is matplotlib in one process and cost the main job more than its
computing, while the pool's workers idled. ``Drawings`` therefore draws each study in a
drawer process (forked from the runner's forkserver) while the main process goes on with the
next study's computing; one study's drawing is in-process when there is nothing to overlap.

What holds whichever way a study is drawn:

- the study folder's lock (and, for an object store run, the local copy's) is held until its
  drawing is written, so a second run into the folder waits, then reuses (the studies of one run
  have distinct names, ``runner.preflight``, so a run never waits for a lock it holds itself);
- a failed figure is written to ``plot_error.json``, the results stay (``draw_plots``); a
  drawer process that dies breaks its pool: each drawing of that pool is drawn once more in a
  process of its own, and the one that dies again is written down as failed;
- ``runner.freshness`` stamps an output only after it was drawn;
- on Ctrl-C (or any error) the drawers are stopped at once and their temporary files removed;
  a stopped drawing leaves no stamp, so the next run draws it again.

A study's summary line is printed when its cases are done; its figures follow.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Iterator

DRAW_FAULT_ENV = "CJOINT_DRAW_FAULT"  # tests: "fail:<study>", "abort:<study>", "hold:<study>:<file>" (comma-separated)
HOLD_LIMIT_S = 120.0  # a held drawing goes on after this, so a broken test cannot hang forever


@dataclass(frozen=True)
class DrawJob:
    """What a drawer needs: a local study folder and its kind; ``reference_dir`` when a report is written."""

    kind: str
    root: str
    name: str
    reference_dir: str | None = None
    fault: str | None = None  # the run's DRAW_FAULT_ENV (a forkserver's workers do not see the run's environment)


@dataclass
class Drawn:
    """What a drawing gave: the figures, the verdicts (None without a report), a warning for the user."""

    plots: list[Path]
    verdicts: Any = None  # runner.reference.verdicts_file.StudyVerdicts
    warning: str | None = None
    wall_time_s: float = 0.0


def draw(job: DrawJob) -> Drawn:
    """Draw one study: its figures, then (with a reference folder) its report, which shows them."""
    from .store import StudyStore

    start = time.perf_counter()
    store = StudyStore(Path(job.root), job.name)
    _hold_for_tests(job)
    if f"abort:{job.name}" in _faults(job):  # a drawer dying in native code
        os.abort()
    plots = draw_plots(job.kind, store, job)
    verdicts = warning = None
    if job.reference_dir is not None:
        from .report import report_study

        verdicts, warning = report_study(store.dir, Path(job.reference_dir))
    return Drawn(plots, verdicts, warning, time.perf_counter() - start)


def draw_plots(kind: str, store, job: DrawJob | None = None) -> list[Path]:
    """The kind's figures, drawn from the stored results; a failed plot is written down, the results stay."""
    from .freshness import plot_if_stale

    try:
        if job is not None and f"fail:{job.name}" in _faults(job):
            raise RuntimeError(f"injected plot failure ({DRAW_FAULT_ENV})")
        plots = plot_if_stale(kind, store)  # redrawn unless code and data are as when last drawn
        store.remove_file("plot_error.json")  # a stale error of an earlier run
        return plots
    except Exception as exc:  # a failed plot must not lose the computed results
        write_plot_error(store, f"{type(exc).__name__}: {exc}")
        return []


def write_plot_error(store, error: str) -> None:
    store.write_json("plot_error.json", {"error": error})


def _faults(job: DrawJob) -> list[str]:
    return [f for f in (job.fault or "").split(",") if f]


def _hold_for_tests(job: DrawJob) -> None:
    """``hold:<study>:<file>``: the drawing of <study> waits until <file> exists (tests of what happens meanwhile);
    it writes ``<file>.waiting`` when it starts waiting."""
    for fault in _faults(job):
        kind, _, rest = fault.partition(":")
        name, _, path = rest.partition(":")
        if kind == "hold" and name == job.name and path:
            Path(path + ".waiting").write_text(str(os.getpid()))
            deadline = time.monotonic() + HOLD_LIMIT_S
            while not Path(path).exists() and time.monotonic() < deadline:
                time.sleep(0.05)


@dataclass
class Pending:
    """A computed study waiting for its drawing: its summary so far, the locks it holds, its job."""

    summary: Any  # runner.run.StudySummary
    locks: list[Any]
    job: DrawJob | None
    future: Future | None = None
    drawn: Drawn | None = None

    def release(self) -> None:
        locks, self.locks = self.locks, []
        for lock in reversed(locks):
            lock.release()


class Drawings:
    """The drawings of a run, in order: drawn here one after another (``processes=0``) or in a pool of
    ``processes`` drawer processes while the caller computes the next study. Use it as a context
    manager: leaving it waits for every drawing, unless it is left by Ctrl-C, which stops them."""

    def __init__(self, processes: int = 0) -> None:
        self.processes = processes
        self.pool: ProcessPoolExecutor | None = None
        self.submitted: set[Future] = set()  # the drawings of the current pool
        self.queue: list[Pending] = []

    def __enter__(self) -> "Drawings":
        return self

    def __exit__(self, kind, exc, tb) -> None:
        """Normally, and on an error of a later study: the drawings are finished (those studies' results are
        whole); on Ctrl-C they are stopped."""
        try:
            if kind is None or issubclass(kind, Exception):
                for _ in self.finished(wait=True):
                    pass
        finally:
            self.stop()

    # -- the caller's side -----------------------------------------------------------------
    def add(self, pending: Pending) -> None:
        """Draw a computed study (now, or in a drawer); its locks are released once it is drawn."""
        self.queue.append(pending)
        if pending.job is None:
            return
        if self.processes <= 0:
            pending.drawn = draw(pending.job)
        else:
            self._submit(pending)

    def finished(self, wait: bool = False) -> Iterator[Pending]:
        """The studies drawn, in the order they were added, their locks released; with ``wait`` all of them."""
        while self.queue:
            head = self.queue[0]
            if not self._settle(head, wait):
                return
            self.queue.pop(0)
            head.release()
            yield head

    def stop(self) -> list[Pending]:
        """Stop every drawing now (Ctrl-C, an error): drawers ended, their temporaries removed, locks released;
        returns the studies whose drawing was not taken (``finished``), in order."""
        from .execution.local_pool import stop_pool
        from .interrupts import ignoring_interrupts

        with ignoring_interrupts():
            if self.pool is not None:
                stop_pool(self.pool)
                self.pool, self.submitted = None, set()
            for pending in self.queue:
                if pending.job is not None:
                    _remove_dead_temporaries(pending.job)
                pending.release()
            stopped, self.queue = self.queue, []
        return stopped

    # -- the pool ----------------------------------------------------------------------------
    def _submit(self, pending: Pending) -> None:
        from .interrupts import deferring_interrupts

        if self.pool is None:
            from .execution.local_pool import forkserver_context

            self.pool = ProcessPoolExecutor(max_workers=self.processes, mp_context=forkserver_context())
        with deferring_interrupts():  # submitting may start a drawer: none may start unknown to the pool
            pending.future = self.pool.submit(draw, pending.job)
        self.submitted.add(pending.future)

    def _settle(self, pending: Pending, block: bool) -> bool:
        """Whether ``pending`` is drawn (its result taken, with ``block`` after waiting for it)."""
        if pending.drawn is not None or pending.job is None:
            return True
        future = pending.future
        assert future is not None
        if not block and not future.done():
            return False
        wait([future])
        try:
            pending.drawn = future.result()
        except BrokenProcessPool:  # a drawer died (in native code) and broke its pool: each of the pool's
            self._end_broken(future)  # drawings is drawn once more, alone, and the one that dies again fails
            pending.drawn = self._alone(pending)
        except Exception as exc:  # noqa: BLE001 - the drawing failed outside the figures: written down, results kept
            pending.drawn = self._failed(pending, f"{type(exc).__name__}: {exc}")
        return True

    def _end_broken(self, future: Future) -> None:
        """End the pool ``future`` broke, if it is still the current one (later drawings get a new one)."""
        from .execution.local_pool import stop_pool

        if self.pool is not None and future in self.submitted:
            stop_pool(self.pool)
            self.pool, self.submitted = None, set()

    def _alone(self, pending: Pending) -> Drawn:
        from .execution.local_pool import forkserver_context, stop_pool
        from .interrupts import deferring_interrupts

        assert pending.job is not None
        _remove_dead_temporaries(pending.job)
        alone = ProcessPoolExecutor(max_workers=1, mp_context=forkserver_context())
        try:
            with deferring_interrupts():
                future = alone.submit(draw, pending.job)
            return future.result()
        except BrokenProcessPool:
            return self._failed(pending, "the drawing process died (crash in native code or abort)")
        except Exception as exc:  # noqa: BLE001
            return self._failed(pending, f"{type(exc).__name__}: {exc}")
        finally:
            stop_pool(alone)

    @staticmethod
    def _failed(pending: Pending, error: str) -> Drawn:
        from .store import StudyStore

        job = pending.job
        assert job is not None
        store = StudyStore(Path(job.root), job.name)
        _remove_dead_temporaries(job)
        write_plot_error(store, error)
        return Drawn([], warning=f"drawing of {job.name} failed: {error}")


def _remove_dead_temporaries(job: DrawJob) -> None:
    from .store import StudyStore

    try:
        StudyStore(Path(job.root), job.name).remove_dead_temporaries()
    except OSError:
        pass


def finish(pending: Pending) -> Any:
    """The study's summary with its drawing: figures, verdicts and the drawing's wall time added."""
    drawn = pending.drawn
    if drawn is None:
        return pending.summary
    return replace(pending.summary, plots=drawn.plots, verdicts=drawn.verdicts,
                   wall_time_s=pending.summary.wall_time_s + drawn.wall_time_s)
