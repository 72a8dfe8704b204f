"""The store's case index is read from the files' footers once while the folder stays as it was (a run
refreshes it several times: before resuming, for the generation, when settling, for units.json), and
read again as soon as any case file changes, also when another process (a worker) rewrote a file
under the same name."""

from __future__ import annotations

import numpy as np
import pytest

from runner.store import CaseOutput, StudyStore


def output(case: int, n: int = 5, scale: float = 1.0) -> CaseOutput:
    t = np.linspace(0.0, 1.0, n)
    return CaseOutput(case, {"time": t, "theta": scale * np.sin(t + case)}, {"time": "s", "theta": "rad"},
                      {"case": case, "key": f"k{case}", "scalars": {}})


@pytest.fixture
def store(tmp_path, monkeypatch):
    store = StudyStore(tmp_path, "s")
    store.prepare()
    reads: list[str] = []
    real = StudyStore._read_schema
    monkeypatch.setattr(StudyStore, "_read_schema", lambda self, path: reads.append(path.name) or real(self, path))
    store.reads = reads
    return store


def test_an_unchanged_folder_is_indexed_once_and_its_schemas_serve_units(store):
    worker = StudyStore(store.root, store.name)  # another object, as a worker process has
    names = [worker.write_batch([output(0), output(1)], 1), worker.write_batch([output(2)], 1)]
    first = store.case_index(refresh=True)
    assert sorted(first) == [0, 1, 2] and len(store.reads) == 2
    assert store.case_index(refresh=True) is first  # unchanged: not read again
    assert store.next_generation() == 2
    assert store.settle() == 0 and store.case_index() is first  # nothing to settle: the index stays
    store.write_manifest([{"case": 0, "status": "ok"}], {}, {"study": "s"})
    reads_before = len(store.reads)
    units = store.units()
    assert units["cases"] == {"time": "s", "theta": "rad"}
    assert store.reads[reads_before:] == ["cases.parquet"]  # the case files' schemas came with the index
    assert sorted(store.reads[:2]) == sorted(names)


def test_a_file_rewritten_elsewhere_under_its_name_is_read_again(store):
    worker = StudyStore(store.root, store.name)
    name = worker.write_batch([output(0), output(1)], 1)
    assert sorted(store.case_index(refresh=True)) == [0, 1]
    worker.settle({1: None})  # another object rewrites the same file without case 1 (same name)
    assert (store.dir / "cases" / name).is_file()
    assert sorted(store.case_index(refresh=True)) == [0]
    assert store.case_index() is store.case_index(refresh=True)


def test_a_new_file_and_a_removed_file_are_seen(store):
    worker = StudyStore(store.root, store.name)
    first = worker.write_batch([output(0)], 1)
    assert sorted(store.case_index(refresh=True)) == [0]
    worker.write_batch([output(0, scale=2.0), output(5)], 2)
    index = store.case_index(refresh=True)
    assert sorted(index) == [0, 5] and index[0][0].generation == 2
    (store.dir / "cases" / first).unlink()
    assert [c.generation for c in store.case_index(refresh=True)[0]] == [2]


def test_after_a_settle_that_changed_nothing_a_worker_s_new_file_is_seen(store):
    """A run's parent settles before its workers write (``prepare``); its first look afterwards sees their files."""
    assert store.settle() == 0  # an empty folder: nothing to settle
    StudyStore(store.root, store.name).write_batch([output(3)], 1)
    assert sorted(store.case_index()) == [3]
