"""One local pool per `cjoint run`: the studies of a run share it, a crash replaces it, Ctrl-C ends it.

Real studies (free_vibration, one case per chunk), real worker processes, real case files; the
pools are counted by ``runner.execution.local_pool.pools_started`` (the pools of the studies, not
the one-process pools that retry suspects after a crash).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

from runner.cli import main
from runner.execution.local_pool import pools_started
from run_support import group_alive, write_studies



def _status(out: Path, name: str) -> list[str]:
    return pd.read_parquet(out / name / "cases.parquet").sort_values("case")["status"].tolist()


def _run(folder: Path, out: Path) -> int:
    return main(["run", str(folder), "--out", str(out), "-q", "--workers", "2", "--no-report"])


def test_the_studies_of_a_run_share_one_pool_and_each_run_starts_its_own(tmp_path, monkeypatch):
    monkeypatch.delenv("CJOINT_FAULT_INJECT", raising=False)
    folder = write_studies(tmp_path, "first", "second", "third")
    before = pools_started()
    assert _run(folder, tmp_path / "a") == 0
    assert pools_started() - before == 1  # three studies of four chunks each, one pool
    assert _run(folder, tmp_path / "b") == 0
    assert pools_started() - before == 2  # the pool ended with the first run; the next run starts its own
    for name in ("first", "second", "third"):
        assert _status(tmp_path / "b", name) == ["ok"] * 4


def test_a_crash_in_one_study_fails_its_case_only_and_the_next_study_gets_a_fresh_pool(tmp_path, monkeypatch):
    monkeypatch.setenv("CJOINT_FAULT_INJECT", "abort:first:2")
    folder = write_studies(tmp_path, "first", "second", "third")
    out = tmp_path / "res"
    before = pools_started()
    assert _run(folder, out) == 1
    assert _status(out, "first") == ["ok", "ok", "failed", "ok"]
    assert "worker process died" in pd.read_parquet(out / "first" / "cases.parquet").set_index("case").loc[2, "error"]
    assert _status(out, "second") == _status(out, "third") == ["ok"] * 4
    assert pools_started() - before == 2  # the broken pool was replaced once, by one the later studies share


def test_ctrl_c_in_the_second_study_exits_130_quickly_and_ends_the_shared_workers(tmp_path):
    folder = write_studies(tmp_path, "first", "second")
    out = tmp_path / "res"
    # the second study's cases are slow (runner.execution.faults.SLEEP_S each): Ctrl-C lands while its workers,
    # the pool's from the first study, run them
    env = {**os.environ, "CJOINT_FAULT_INJECT": ",".join(f"sleep:second:{i}" for i in range(4))}
    proc = subprocess.Popen([sys.executable, "-m", "runner.cli", "run", str(folder), "--out", str(out), "-q",
                             "--workers", "2", "--no-report"], start_new_session=True, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not (out / "first" / "cases.parquet").exists():
        time.sleep(0.05)
    assert (out / "first" / "cases.parquet").exists(), "the first study did not finish"
    time.sleep(1.0)  # the second study's first cases are sleeping in the workers
    os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole group
    sent = time.monotonic()
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err.decode()
    assert time.monotonic() - sent < 10
    assert b"Traceback" not in err
    while time.monotonic() < sent + 10 and group_alive(proc.pid):  # workers and forkserver end with the run
        time.sleep(0.1)
    assert not group_alive(proc.pid)
    assert _status(out, "first") == ["ok"] * 4
    assert not (out / "second" / "cases.parquet").exists() or len(_status(out, "second")) < 4
