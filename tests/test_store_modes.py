"""The pieces of the Dask store modes, in this process: returned chunks, the client's writes, the
environment comparison, which FMUs a run needs. (The cluster itself: test_dask_blind_workers.py.)"""

from __future__ import annotations

from dataclasses import replace

import pytest

from runner.execution.env_check import WorkerEnvironmentError, differences, environment, guarded
from runner.execution.fmu_transfer import digest_of, fmus_needed
from runner.execution.store_modes import check_shared, run_chunk_returning, store_returned
from runner.execution.worker import run_chunk
from runner.run import build_tasks
from runner.store import StoreError, StudyStore
from runner.study.load import load_study_text

STUDY = """\
name: modes
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.05
  torque: {law: polynomial, a: 1.0, y: 0.5}
initial: {theta: 1.0}
simulation: {t_end: 2, dt: 0.02}
sweep:
  parameters:
    model.torque.y: [0.5, -50.0, 1.0]
"""


def tasks_for(root):
    study = load_study_text(STUDY)
    tasks, _, _ = build_tasks(study, root, None)
    StudyStore(root, study.name).prepare()
    return tasks


def test_a_returned_chunk_stores_the_files_a_shared_worker_writes(tmp_path):
    shared, client = tmp_path / "shared", tmp_path / "client"
    run_chunk(tasks_for(shared))  # what a worker that sees the folder writes
    tasks = tasks_for(client)
    returned = run_chunk_returning(tasks)
    assert len(returned.files) == 1  # the chunk's one batch: cases 0 and 2 (case 1 escapes the well: no copy)
    assert [r.status for r in returned.records] == ["ok", "failed", "ok"]
    assert [r.file for r in returned.records] == [*returned.files, "", *returned.files]
    assert not list((client / "modes" / "cases").iterdir())  # the worker wrote nothing into the client's folder
    records = store_returned(returned, tasks)
    assert [r.status for r in records] == ["ok", "failed", "ok"]
    [ours], [theirs] = (sorted((root / "modes" / "cases").iterdir()) for root in (client, shared))
    assert ours.read_bytes() == theirs.read_bytes()  # the very file a shared-mode worker writes
    assert StudyStore(client, "modes").stored_cases() == [0, 2]


def test_the_client_refuses_bytes_that_are_not_a_case_file(tmp_path):
    tasks = tasks_for(tmp_path)
    returned = run_chunk_returning(tasks[:1])
    store = StudyStore(tmp_path, "modes")
    [(name, data)] = returned.files.items()
    with pytest.raises(StoreError, match="not a batch file"):
        store.write_batch_bytes(name, data[:-100])  # truncated in transit
    with pytest.raises(StoreError, match="not a batch file's name"):
        store.write_batch_bytes("../../elsewhere.parquet", data)
    assert store.stored_cases() == [] and not list((store.dir / "cases").iterdir())
    with pytest.raises(StoreError, match="outside the results folder"):
        StudyStore(tmp_path, "../elsewhere").write_batch_bytes(name, data)
    records = store_returned(replace(returned, files={name: data[:-100]}), tasks[:1])
    assert records[0].status == "failed" and "not a batch file" in records[0].error


def test_an_ok_record_without_a_file_is_a_failure(tmp_path):
    tasks = tasks_for(tmp_path)
    returned = run_chunk_returning(tasks[:1])
    returned.files.clear()
    assert store_returned(returned, tasks[:1])[0].error == "the worker returned no batch file for this case"
    records = run_chunk_returning(tasks[:1]).records  # ok, but its file is in no folder of this process
    assert "where this process cannot see it" in check_shared(records, tasks[:1])[0].error


def test_environment_differences_name_the_package_and_both_versions():
    mine = environment()
    assert "code_checksum" in mine and "package numpy" in mine
    theirs = {**mine, "package numpy": "0.0.0+other"}
    del theirs["package scipy"]
    assert differences(mine, theirs) == [f"package numpy 0.0.0+other (client {mine['package numpy']})",
                                         f"package scipy missing (client {mine['package scipy']})"]
    assert differences(mine, dict(mine)) == []
    assert guarded(len, mine, [1, 2]) == 2
    with pytest.raises(WorkerEnvironmentError, match="package numpy"):
        guarded(len, theirs, [1, 2])


def test_a_run_needs_the_fmus_of_its_backend_override_or_of_its_cases(tmp_path):
    tasks = tasks_for(tmp_path)
    assert fmus_needed(tasks) == set()
    from dataclasses import replace

    assert fmus_needed([replace(tasks[0], backend="fmu_py")]) == {"py"}
    fmu_case = replace(tasks[0], case={**tasks[0].case, "simulation": {**tasks[0].case["simulation"], "backend": "fmu"}})
    assert fmus_needed([fmu_case, tasks[1]]) == {"c"}
    assert digest_of({"a": b"1", "b": b"2"}) != digest_of({"a": b"2", "b": b"1"})
