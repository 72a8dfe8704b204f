"""A run's studies compute at once on its one pool (``runner.pipeline``): a later study's cases run while an
earlier study's still do, and every guarantee of one study at a time holds.

Real CLI runs, real worker processes, real Parquet. An earlier study is kept busy by the test hook
``CJOINT_FAULT_INJECT=sleep:<study>:<case>`` (that case takes ``SLEEP_S`` longer), so what the later
studies do meanwhile is read from the files: which batch file was written first, what is stored when
Ctrl-C lands. Nothing is timed but the exit after Ctrl-C.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

from runner.cli import main
from runner.execution.faults import FAULT_ENV
from runner.execution.local_pool import pools_started
from runner.files import TMP_MARK, FolderLock
from runner.paths import ROOT
from runner.store import StudyStore
from run_support import assert_same_results, group_alive, launch_run, wait_until, write_studies


def _run(folder: Path, out: Path, *extra: str) -> int:
    return main(["run", str(folder), "--out", str(out), "-q", "--workers", "2", "--no-report", *extra])


def _status(out: Path, name: str) -> list[str]:
    return pd.read_parquet(out / name / "cases.parquet").sort_values("case")["status"].tolist()


def _written_ns(out: Path, name: str, case: int) -> int:
    path = StudyStore(out, name).case_file(case)
    assert path is not None, f"{name} case {case} not stored"
    return Path(path).stat().st_mtime_ns


def test_later_studies_compute_in_the_pool_while_an_earlier_case_runs_and_finish_in_order(
        tmp_path, monkeypatch, capsys):
    # b is one case (one chunk: run in the main process when it was a run of its own), c two
    folder, out = write_studies(tmp_path, "a", "b", "c", cases={"b": 1, "c": 2}), tmp_path / "res"
    monkeypatch.setenv(FAULT_ENV, "sleep:a:0")
    before = pools_started()
    assert _run(folder, out) == 0
    assert pools_started() - before == 1
    slow = _written_ns(out, "a", 0)
    # written while a's case 0 slept in one worker: b and c ran in the other, before a was finished
    assert all(_written_ns(out, name, case) < slow for name, case in (("b", 0), ("c", 0), ("c", 1)))
    assert _status(out, "a") == ["ok"] * 4 and _status(out, "b") == ["ok"] and _status(out, "c") == ["ok"] * 2
    lines = [line for line in capsys.readouterr().out.splitlines() if "cases ok" in line]
    assert [line.split("] ")[1].split(":")[0] for line in lines] == ["a", "b", "c"]  # the studies' order
    assert lines[0].startswith("[study 1/3]") and lines[2].startswith("[study 3/3]")
    for name in ("a", "b", "c"):  # each folder's manifest was written after its own cases
        manifest = (out / name / "cases.parquet").stat().st_mtime_ns
        assert manifest >= max(_written_ns(out, name, c) for c in StudyStore(out, name).stored_cases())


def test_a_crash_in_a_later_study_fails_its_case_only_while_the_earlier_study_goes_on(tmp_path, monkeypatch):
    folder, out = write_studies(tmp_path, "a", "b", "c", cases={"b": 2}), tmp_path / "res"
    # b's case 0 kills its worker while a's case 0 sleeps in the other: the pool breaks under both studies
    monkeypatch.setenv(FAULT_ENV, "sleep:a:0,abort:b:0")
    before = pools_started()
    assert _run(folder, out) == 1
    assert _status(out, "a") == ["ok"] * 4  # its case cut off by the crash was run again alone
    assert _status(out, "b") == ["failed", "ok"]
    errors = pd.read_parquet(out / "b" / "cases.parquet").set_index("case")["error"]
    assert "worker process died" in errors[0]
    assert _status(out, "c") == ["ok"] * 4
    assert pools_started() - before == 2  # the broken pool was replaced once
    assert not list(out.rglob(f"*{TMP_MARK}*"))


def test_a_busy_later_folder_is_not_waited_for_ahead_of_its_turn(tmp_path):
    folder, out = write_studies(tmp_path, "a", "b"), tmp_path / "res"
    lock = FolderLock(out / "b").acquire()  # another run holds b
    try:
        run = launch_run([str(folder), "--out", str(out), "-q", "--workers", "2", "--no-report"],
                      {FAULT_ENV: "sleep:a:0"}, tmp_path / "run.err")
        # the look-ahead found b busy while a computed: a was finished all the same, then b is waited for
        wait_until(lambda: "waiting for it to finish" in (tmp_path / "run.err").read_text(), "the run to wait for b")
        assert _status(out, "a") == ["ok"] * 4
        assert not (out / "b" / "cases.parquet").exists()
    finally:
        lock.release()
    stdout, _ = run.communicate(timeout=120)
    assert run.returncode == 0, (tmp_path / "run.err").read_text()
    assert "b: 4/4 cases ok" in stdout and _status(out, "b") == ["ok"] * 4


def test_ctrl_c_with_two_studies_in_flight_exits_130_and_keeps_both_studies_finished_cases(tmp_path):
    folder, out = write_studies(tmp_path, "a", "b"), tmp_path / "res"
    proc = launch_run([str(folder), "--out", str(out), "-q", "--workers", "2", "--no-report"],
                   {FAULT_ENV: "sleep:a:0"}, tmp_path / "run.err")
    # a's case 0 sleeps; its other cases and all of b's are computed in the other worker meanwhile
    wait_until(lambda: len(StudyStore(out, "b").stored_cases()) == 4 if (out / "b" / "cases").is_dir() else False,
           "b's cases to be stored while a's case 0 runs")
    assert not (out / "a" / "cases.parquet").exists()
    time.sleep(0.5)  # b's last records reach the run (a's case 0 sleeps on)
    os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole group
    sent = time.monotonic()
    stdout, _ = proc.communicate(timeout=30)
    err = (tmp_path / "run.err").read_text()
    assert proc.returncode == 130, err
    assert time.monotonic() - sent < 10
    assert "Traceback" not in err
    wait_until(lambda: not group_alive(proc.pid), "the run's processes to end", timeout=10)
    assert not list(out.rglob(f"*{TMP_MARK}*"))
    # both studies were written down as interrupted, in order, a with the three cases it got
    assert "a: 3/4 cases ok" in stdout and stdout.count("[INTERRUPTED]") == 2
    assert stdout.index("] a: ") < stdout.index("] b: ")
    for name in ("a", "b"):
        assert json.loads((out / name / "provenance.json").read_text())["interrupted"] is True
    done = subprocess.run([sys.executable, "-m", "runner.cli", "run", str(folder), "--out", str(out), "-q",
                           "--workers", "2", "--no-report"], capture_output=True, text=True, timeout=300,
                          env={k: v for k, v in os.environ.items() if k != FAULT_ENV})
    assert done.returncode == 0, done.stderr
    assert "a: 4/4 cases ok, 0 failed, 3 reused" in done.stdout  # every case finished before Ctrl-C was kept
    assert "b: 4/4 cases ok, 0 failed, 4 reused" in done.stdout


# thesis studies of several kinds whose cases overlap in one run (one chunk each, or a few)
OVERLAPPED = [ROOT / "studies" / "thesis" / f"{name}.yaml" for name in
              ("fig3_9_phase_portrait", "fig4_2_linear_tau2", "ch5_2_1_free_release", "fig3_10_well_flip")]


def test_studies_computed_at_once_give_the_results_of_studies_run_one_at_a_time(tmp_path):
    together, alone = tmp_path / "together", tmp_path / "alone"
    assert main(["run", *map(str, OVERLAPPED), "--out", str(together), "-q", "--workers", "2", "--no-report"]) == 0
    for study in OVERLAPPED:  # one study per run: a study of one chunk runs in the run's own process
        assert main(["run", str(study), "--out", str(alone), "-q", "--workers", "2", "--no-report"]) == 0
    assert_same_results(together, alone, [study.stem for study in OVERLAPPED])
