"""Progress of a run a person can follow: "study k of N", cases done, and an ETA over every study of the run.

On a terminal a rich progress bar (transient: the summary lines stay) shows the current
study and, for a run of several studies, the whole run. Off a terminal (CI logs, ``| tee``,
``nohup``) nothing redraws, so plain lines are printed instead: one when a study starts,
one every ``interval`` seconds while it runs (so a 240 s study is not silent), and the
study's summary line when it finishes, each with "study k/N" and the run's ETA.

The ETA is the mean wall time of the cases run so far times the cases still to run
(reused cases cost nothing and are not counted as run). Cases of different studies cost
different times, so it is an estimate that improves as the run goes on.

Batchable kinds compute a batch of cases in one call (``runner.execution.chunks.batch_cases``
cases), so such a study advances batch by batch: a worker hands each batch's records back
as soon as its files are written (``local_pool``: through a queue, while the rest of its
chunk runs), not when its whole chunk is done. On Dask a chunk still comes back whole.

``begin_run`` (``cjoint run``) states the run's studies; ``study_progress`` wraps one
study's execution; ``finished_line`` is the summary line with the run's position. Without
``begin_run`` (``cjoint.run``, one study) a study is "study 1/1".
"""

from __future__ import annotations

import os
import sys
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator, TextIO

INTERVAL_ENV = "CJOINT_PROGRESS_INTERVAL"  # seconds between lines off a terminal (tests set it small)
DEFAULT_INTERVAL = 10.0


def interval() -> float:
    """Seconds between progress lines off a terminal: $CJOINT_PROGRESS_INTERVAL, else 10 s."""
    raw = os.environ.get(INTERVAL_ENV, "")
    try:
        value = float(raw) if raw else DEFAULT_INTERVAL
    except ValueError:
        raise ValueError(f"{INTERVAL_ENV}={raw!r} is not a number of seconds") from None
    if not value > 0:
        raise ValueError(f"{INTERVAL_ENV}={raw!r} must be > 0 seconds")
    return value


@dataclass
class RunProgress:
    """Counts over a whole run: studies started, cases done and run, for "study k/N" and the ETA."""

    cases: list[int]  # cases of each study of the run, in order
    started_at: float = field(default_factory=lambda: time.monotonic())
    study: int = 0  # the current study, 1-based (0: none started)
    done: int = 0  # cases finished (run or reused) in the whole run
    ran: int = 0  # cases actually run (reused ones cost nothing)

    @property
    def studies(self) -> int:
        return len(self.cases)

    @property
    def total(self) -> int:
        return sum(self.cases)

    def position(self) -> str:
        return f"study {self.study}/{self.studies}"

    def eta_s(self) -> float | None:
        """Seconds the rest of the run should take, None before a case has run."""
        if self.ran == 0:
            return None
        return (time.monotonic() - self.started_at) / self.ran * max(0, self.total - self.done)

    def eta_text(self) -> str:
        if self.done >= self.total:
            return "run done"
        eta = self.eta_s()
        return "ETA unknown until a case finishes" if eta is None else f"ETA {duration(eta)} for the run"


_current: RunProgress | None = None


def begin_run(case_counts: list[int]) -> RunProgress:
    """Start counting a run of studies with these case counts (``cjoint run`` calls it once)."""
    global _current
    _current = RunProgress(list(case_counts))
    return _current


def duration(seconds: float) -> str:
    """"42 s", "3.5 min", "2.1 h"."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


@contextmanager
def study_progress(name: str, total: int, enabled: bool,
                   stream: TextIO | None = None) -> Iterator[Callable[[Any], None]]:
    """Around one study's execution; yields ``advance(record)``, to be called once per finished case."""
    global _current
    run = _current
    if run is None or run.study >= run.studies:  # no begin_run, or a study beyond the stated ones
        run = _current = RunProgress([total])
    run.study += 1
    stream = stream or sys.stdout
    if not enabled:
        yield lambda record: _count(run, record)
    elif stream.isatty():
        with _bar(run, name, total) as advance:
            yield advance
    else:
        with _lines(run, name, total, stream) as advance:
            yield advance


def finished_line(line: str) -> str:
    """A study's summary line with its position in the run and the run's ETA."""
    run = _current
    if run is None:
        return line
    return f"[{run.position()}] {line}" + ("" if run.done >= run.total else f"; {run.eta_text()}")


def _count(run: RunProgress, record: Any) -> None:
    run.done += 1
    if not getattr(record, "cached", False):
        run.ran += 1


@contextmanager
def _bar(run: RunProgress, name: str, total: int) -> Iterator[Callable[[Any], None]]:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                        TimeRemainingColumn(), transient=True, disable=total <= 1 and run.studies <= 1)
    study = progress.add_task(f"{run.position()} {name}", total=total)
    whole = progress.add_task("all studies", total=run.total, completed=run.done) if run.studies > 1 else None

    def advance(record: Any) -> None:
        _count(run, record)
        progress.advance(study)
        if whole is not None:
            progress.advance(whole)

    with progress:
        yield advance


@contextmanager
def _lines(run: RunProgress, name: str, total: int, stream: TextIO) -> Iterator[Callable[[Any], None]]:
    every = interval()
    start = time.monotonic()
    done = [0]
    lock = threading.Lock()
    stop = threading.Event()

    def say(text: str) -> None:
        with lock:
            print(f"[{run.position()}] {name}: {text}", file=stream, flush=True)

    def state() -> str:
        return (f"{done[0]}/{total} cases done, {duration(time.monotonic() - start)} so far; "
                f"{run.eta_text()}")

    def tick() -> None:
        while not stop.wait(every):
            say(state())

    def advance(record: Any) -> None:
        with lock:
            done[0] += 1
            _count(run, record)

    say(f"started, {total} cases; {run.eta_text()}")
    ticker = threading.Thread(target=tick, name="cjoint-progress", daemon=True)
    ticker.start()
    try:
        yield advance
    finally:
        stop.set()
        ticker.join()
