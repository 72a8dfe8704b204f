"""Faults: failing, diverging, crashing and over-time cases; kill and resume; local vs dask."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pyarrow.dataset as ds
import pytest

from cjoint import load_case
from runner.cli import main
from runner.files import TMP_MARK
from runner.store import StudyStore

SWEEP = """\
name: faults
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.05
  torque: {law: polynomial, a: 1.0, y: 0.5}
initial: {theta: 1.0}
simulation: {t_end: 20, dt: 0.02}
sweep:
  parameters:
    model.torque.y: [0.5, 0.0, -50.0, 1.0, 2.0]
"""

TIMING = {"wall_time_s", "cached"}


def manifest(folder) -> pd.DataFrame:
    return pd.read_parquet(folder / "cases.parquet").set_index("case")


def test_failing_and_diverging_cases_do_not_stop_the_sweep(write_study, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("CJOINT_FAULT_INJECT", "raise:faults:1")
    out = tmp_path / "res"
    assert main(["run", str(write_study(SWEEP)), "--out", str(out), "-q", "--workers", "2"]) == 1
    m = manifest(out / "faults")
    assert m.loc[[0, 3, 4], "status"].tolist() == ["ok"] * 3
    assert m.loc[1, "status"] == "failed" and "fault injected" in m.loc[1, "error"]
    assert m.loc[2, "status"] == "failed" and "bound" in m.loc[2, "error"]  # y = -50 escapes the well
    assert "2 failed" in capsys.readouterr().out


def test_a_crashing_worker_fails_only_its_case(write_study, tmp_path, monkeypatch):
    monkeypatch.setenv("CJOINT_FAULT_INJECT", "abort:faults:3")
    out = tmp_path / "res"
    assert main(["run", str(write_study(SWEEP)), "--out", str(out), "-q", "--workers", "2"]) == 1
    m = manifest(out / "faults")
    assert m.loc[3, "status"] == "failed" and "worker process died" in m.loc[3, "error"]
    assert m.loc[[0, 1, 4], "status"].tolist() == ["ok"] * 3
    assert StudyStore(out, "faults").stored_cases() == [0, 1, 4]


def test_time_limit_fails_the_case(write_study, tmp_path):
    text = SWEEP.replace("simulation: {t_end: 20, dt: 0.02}",
                         "simulation: {t_end: 20000, dt: 0.02, method: rk4, step: 0.001, time_limit: 0.5}")
    text = text.replace("[0.5, 0.0, -50.0, 1.0, 2.0]", "[0.5]")
    out = tmp_path / "res"
    start = time.monotonic()
    assert main(["run", str(write_study(text)), "--out", str(out), "-q", "--workers", "1"]) == 1
    assert time.monotonic() - start < 30
    assert "time limit" in manifest(out / "faults").loc[0, "error"]


KILL_SWEEP = SWEEP.replace("[0.5, 0.0, -50.0, 1.0, 2.0]", "{start: 0.0, stop: 2.0, num: 16}").replace(
    "simulation: {t_end: 20, dt: 0.02}", "simulation: {t_end: 150, dt: 0.01, method: rk4, step: 0.01}")


def test_sigkill_then_resume_equals_an_uninterrupted_run(write_study, tmp_path):
    path = write_study(KILL_SWEEP)
    env = dict(os.environ)
    env.pop("CJOINT_FAULT_INJECT", None)
    killed = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "runner.cli", "run", str(path), "--out", str(killed), "-q",
                             "--workers", "2"], start_new_session=True, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    cases = killed / "faults" / "cases"

    def stored() -> list[int]:  # the cases of every whole batch file (footers only)
        return StudyStore(killed, "faults").stored_cases() if cases.is_dir() else []

    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(stored()) < 3:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    done_before = len(stored())
    assert 3 <= done_before < 16, "the kill must land part-way through the sweep"
    assert main(["run", str(path), "--out", str(killed), "-q", "--workers", "2"]) == 0
    clean = tmp_path / "clean"
    assert main(["run", str(path), "--out", str(clean), "-q", "--workers", "2"]) == 0
    a, b = manifest(killed / "faults"), manifest(clean / "faults")
    assert sorted(a.index) == list(range(16))
    assert int(a["cached"].sum()) == done_before
    pd.testing.assert_frame_equal(a.drop(columns=list(TIMING)), b.drop(columns=list(TIMING)))
    assert stored() == list(range(16)) and not list(cases.glob(f".*{TMP_MARK}*"))
    whole = ds.dataset(cases).to_table().to_pandas()  # settled: each case once, in one call
    assert sorted(whole["case"].unique()) == list(range(16)) and len(whole) == len(ds.dataset(clean / "faults" / "cases").to_table())
    for i in range(16):
        pd.testing.assert_frame_equal(load_case(killed / "faults", i), load_case(clean / "faults", i))


def test_local_and_dask_executors_give_identical_manifests(write_study, tmp_path):
    pytest.importorskip("dask.distributed")
    text = SWEEP.replace("[0.5, 0.0, -50.0, 1.0, 2.0]", "[0.5, 0.0, 1.0, 2.0]")
    path = write_study(text)
    assert main(["run", str(path), "--out", str(tmp_path / "local"), "-q", "--workers", "2"]) == 0
    assert main(["run", str(path), "--out", str(tmp_path / "dask"), "-q", "--workers", "2", "--executor", "dask"]) == 0
    a, b = manifest(tmp_path / "local" / "faults"), manifest(tmp_path / "dask" / "faults")
    pd.testing.assert_frame_equal(a.drop(columns=list(TIMING)), b.drop(columns=list(TIMING)))


BATCHED_SWEEPS = """\
name: batched
kind: frequency_sweep
model: {inertia: 1.0, damping: 0.1, torque: {law: polynomial, a: 1.0, y: 0.5}}
forcing: {amplitude: 0.15}
frequencies: {start: 0.9, stop: 1.5, num: 3}
integration: {steps_per_period: 24, settle_periods: 40, initial_settle_periods: 60, settle_tol: 0.001,
              measure_periods: 2}
sweep:
  parameters:
    model.damping: [0.05, 0.4, 0.1, 0.2, 0.3, 0.15]
"""


def test_a_batched_case_is_the_same_in_any_chunk(write_study, tmp_path):
    # 1 worker batches all six sweeps together, 2 workers split them into other chunks: with adaptive
    # settling every lane stops at its own criterion, so the case files agree bit for bit
    path = write_study(BATCHED_SWEEPS)
    for workers in ("1", "2"):
        assert main(["run", str(path), "--out", str(tmp_path / workers), "-q", "--workers", workers]) == 0
    from runner.execution.chunks import chunked

    assert len(chunked(list(range(6)), 1, True)) < len(chunked(list(range(6)), 2, True))
    for i in range(6):
        pd.testing.assert_frame_equal(load_case(tmp_path / "1" / "batched", i), load_case(tmp_path / "2" / "batched", i))
    a, b = manifest(tmp_path / "1" / "batched"), manifest(tmp_path / "2" / "batched")
    pd.testing.assert_frame_equal(a.drop(columns=list(TIMING)), b.drop(columns=list(TIMING)))


@pytest.mark.parametrize("cases, workers", [(2000, 2), (2000, 1), (100, 2), (7, 2), (20000, 8)])
def test_guided_chunks_cover_the_cases_in_order_and_shrink_towards_the_end(cases, workers):
    from runner.execution.chunks import MAX_CHUNK, chunked

    chunks = chunked(list(range(cases)), workers, True)
    assert [t for c in chunks for t in c] == list(range(cases))
    sizes = [len(c) for c in chunks]
    assert max(sizes) <= MAX_CHUNK and all(a >= b for a, b in zip(sizes, sizes[1:]))
    assert sizes[-2] <= max(1, cases // (64 * workers)) if len(sizes) > 1 else True
    assert chunked(list(range(cases)), workers, False) == [[t] for t in range(cases)]
