"""Batched studies advance as their batches finish, not as whole chunks come back.

A chunk of a batchable kind holds several batches (runner.execution.worker.BATCH cases each);
its records used to come back only with the whole chunk, so a study's progress stood still
for the chunk's length. Here a case of a chunk's second batch is made slow
(CJOINT_FAULT_INJECT=sleep, runner.execution.faults.SLEEP_S): the first batch's records must
arrive, and be counted in the progress lines, while the second batch is still running. Real
cases (forced_response, a batchable kind), real worker processes, real case files.
"""

from __future__ import annotations

import io
import re
import time
from pathlib import Path

import numpy as np
import pytest

from runner import progress as pg
from runner.execution import RunOptions, chunked, execute
from runner.execution.faults import FAULT_ENV, SLEEP_S
from runner.execution.local_pool import run_local
from runner.execution.worker import BATCH
from runner.run import build_tasks
from runner.store import StudyStore
from runner.study import load_study


def _study(tmp_path: Path, cases: int) -> Path:
    amplitudes = ", ".join(f"{a:.5f}" for a in np.linspace(0.05, 0.3, cases))
    path = tmp_path / "many.yaml"
    path.write_text(f"""\
name: many
kind: forced_response
model: {{inertia: 1.0, damping: 1.0, torque: {{law: polynomial, a: 1.0, y: 0.5}}}}
forcing: {{amplitude: 0.1, frequency: 2.5}}
integration: {{steps_per_period: 32, transient_periods: 5, window_periods: 9, max_period: 4, lyapunov_periods: 0,
               samples_per_period: 8}}
sweep:
  parameters:
    forcing.amplitude: [{amplitudes}]
""")
    return path


def _tasks(tmp_path: Path, cases: int, slow: list[int], monkeypatch):
    monkeypatch.setenv(FAULT_ENV, ",".join(f"sleep:many:{i}" for i in slow))
    root = tmp_path / "out"
    study = load_study(_study(tmp_path, cases))
    tasks, _, _ = build_tasks(study, root, None)
    store = StudyStore(root, "many")
    store.prepare()
    return tasks, store


def test_a_pool_hands_back_each_batch_as_it_finishes(tmp_path, monkeypatch):
    per_chunk = BATCH + 4  # one full batch, then a short one whose first case is slow
    tasks, store = _tasks(tmp_path, 2 * per_chunk, [BATCH, per_chunk + BATCH], monkeypatch)
    chunks = [tasks[:per_chunk], tasks[per_chunk:]]
    arrived: dict[int, float] = {}
    for record in run_local(chunks, workers=2):
        assert record.ok, record.error
        assert record.case not in arrived  # each case once, though its batch came twice (queue and result)
        arrived[record.case] = time.monotonic()
    assert sorted(arrived) == list(range(2 * per_chunk))
    for first in (0, per_chunk):
        batch1 = [arrived[first + i] for i in range(BATCH)]
        batch2 = [arrived[first + i] for i in range(BATCH, per_chunk)]
        assert max(batch1) < min(batch2) - 0.5 * SLEEP_S  # the first batch was delivered before the slow one ran
    assert all(store.case_file(i) is not None for i in arrived)


def test_a_captured_run_counts_the_first_batch_while_the_second_runs(tmp_path, monkeypatch):
    cases = 4 * BATCH + 4  # one worker: the first chunk is a quarter plus one, two batches (runner.execution.chunks)
    assert len(chunked(list(range(cases)), 1, True)[0]) > BATCH
    tasks, store = _tasks(tmp_path, cases, [BATCH], monkeypatch)
    monkeypatch.setenv(pg.INTERVAL_ENV, "0.2")
    pg.begin_run([cases])
    out = io.StringIO()  # not a terminal: plain lines
    with pg.study_progress("many", cases, enabled=True, stream=out) as advance:
        outcome = execute(tasks, store, RunOptions(workers=1, progress=True), on_record=advance)
    assert outcome.ran == cases and all(r.ok for r in outcome.records)
    counts = [int(m.group(1)) for m in re.finditer(r"\] many: (\d+)/%d cases done" % cases, out.getvalue())]
    # during the slow case of the second batch the first batch is counted (before: 0 until the chunk was back)
    assert counts.count(BATCH) >= 0.5 * SLEEP_S / 0.2, out.getvalue()
    assert counts == sorted(counts) and counts[0] in (0, BATCH)
