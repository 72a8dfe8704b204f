"""Batches and chunks sized by the cases' work (cases x steps), not a fixed count."""

from __future__ import annotations

from types import SimpleNamespace

from runner.execution import chunks as chunking
from runner.execution.chunks import BATCH, MAX_BATCH, MAX_CHUNK, WORK_PER_BATCH, batch_cases, case_steps, chunked


def _tasks(n: int, case: dict | None) -> list:
    return [SimpleNamespace(index=i, case=case) for i in range(n)]


def test_steps_come_from_the_simulation_block():
    assert case_steps({"simulation": {"t_end": 2, "dt": 0.01, "step": 0.01}}) == 200
    assert case_steps({"simulation": {"t_end": 10, "t_start": 5, "dt": 0.05}}) == 100
    assert case_steps({"integration": {"steps_per_period": 32}}) is None
    assert case_steps({"simulation": {"t_end": 0, "dt": 0.01}}) is None


def test_short_cases_take_large_batches_and_long_or_unknown_ones_the_least():
    short = _tasks(10, {"simulation": {"t_end": 2, "dt": 0.01}})
    assert batch_cases(short) == min(MAX_BATCH, WORK_PER_BATCH // 200) > BATCH
    assert batch_cases(_tasks(10, {"simulation": {"t_end": 1e4, "dt": 0.01}})) == BATCH
    assert batch_cases(_tasks(10, {"simulation": {"t_end": 1e5, "dt": 1e-6}})) == BATCH
    assert batch_cases(_tasks(10, {"simulation": {"t_end": 1, "dt": 1e-6, "step": 1e-9}})) == BATCH
    assert batch_cases(_tasks(10, None)) == BATCH
    assert batch_cases(_tasks(10, {"simulation": {"t_end": 1, "dt": 1.0}})) == MAX_BATCH


def test_a_chunk_of_short_cases_holds_a_whole_batch_and_the_cases_stay_in_order():
    tasks = _tasks(10_000, {"simulation": {"t_end": 2, "dt": 0.01}})
    cut = chunked(tasks, 2, True)
    assert [t.index for c in cut for t in c] == list(range(10_000))
    assert max(map(len, cut)) == batch_cases(tasks) > MAX_CHUNK
    unknown = chunked(_tasks(10_000, None), 2, True)
    assert max(map(len, unknown)) == MAX_CHUNK


def test_without_work_sizing_chunks_keep_max_chunk(monkeypatch):
    monkeypatch.setattr(chunking, "WORK_PER_BATCH", 0)
    assert max(map(len, chunked(_tasks(5_000, {"simulation": {"t_end": 2, "dt": 0.01}}), 1, True))) == MAX_CHUNK
