"""Ctrl-C at random moments of `cjoint run`: every exit is 130 (or 0, the run had finished) within 10 s,
without a traceback, the finished cases are kept, and a resume equals an uninterrupted run bit for bit.

The signal goes to the run's whole process group, as a terminal's Ctrl-C does (the workers get it
too). The moments are drawn from the start-up (reading the study, importing the kinds, starting the
workers), the cases and the end (manifest, plots, provenance). Not covered: the first ~0.3 s, in
which the interpreter starts and runner/cli.py builds its parser outside its KeyboardInterrupt
handler (a Ctrl-C there prints Python's own traceback).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from runner.cli import main
from runner.execution import VOLATILE_COLUMNS
from runner.files import TMP_MARK
from runner.store import META_KEY, StudyStore

STUDY = """\
name: ctrlc
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.05
  torque: {law: polynomial, a: 1.0, y: 0.5}
initial: {theta: 1.0}
simulation: {t_end: 20, dt: 0.01, method: rk4, step: 0.01}
sweep:
  parameters:
    model.torque.y: {start: 0.0, stop: 2.0, num: 8}
"""
CASES = 8
EXIT_WITHIN_S = 10.0
EARLIEST_S = 0.6  # see the module docstring
PARALLEL = 2  # interrupted runs at a time


def _launch(path: Path, out: Path, workers: int, log: Path) -> subprocess.Popen:
    env = {k: v for k, v in os.environ.items() if k != "CJOINT_FAULT_INJECT"}
    with open(log, "w") as err:
        return subprocess.Popen([sys.executable, "-m", "runner.cli", "run", str(path), "--out", str(out), "-q",
                                 "--workers", str(workers), "--no-report"], start_new_session=True, env=env,
                                stdout=subprocess.DEVNULL, stderr=err)


def _tables(folder: Path) -> dict[int, object]:
    """Each stored case's table with its units and its metadata less where it sits in its batch file
    (a resumed run cuts other batches than a clean one)."""
    store = StudyStore(folder.parent, folder.name)
    out = {}
    for case in store.stored_cases():
        table = store.case_table(case)
        meta = {k: v for k, v in json.loads(table.schema.metadata[META_KEY]).items() if k != "rows"}
        out[case] = table.replace_schema_metadata({META_KEY: json.dumps(meta, sort_keys=True).encode()})
    return out


def _manifest(folder: Path) -> pd.DataFrame:
    m = pd.read_parquet(folder / "cases.parquet").set_index("case")
    return m[[c for c in m.columns if c not in VOLATILE_COLUMNS]]


def _interrupt_and_resume(path: Path, tmp: Path, moments: int, seed: int) -> None:
    clean = tmp / "clean"
    start = time.monotonic()
    assert _launch(path, clean, 2, tmp / "clean.err").wait(timeout=600) == 0
    duration = time.monotonic() - start
    reference_tables, reference_manifest = _tables(clean / "ctrlc"), _manifest(clean / "ctrlc")
    assert len(reference_tables) == CASES

    delays = np.random.default_rng(seed).uniform(EARLIEST_S, 1.2 * duration, moments)
    outcomes = []
    for batch in range(0, moments, PARALLEL):
        runs = []
        for n in range(batch, min(batch + PARALLEL, moments)):
            out, log = tmp / f"run{n}", tmp / f"run{n}.err"
            runs.append((n, out, log, _launch(path, out, 1 + n % 2, log), time.monotonic() + delays[n]))
        for n, out, log, proc, at in runs:
            time.sleep(max(0.0, at - time.monotonic()))
            sent = time.monotonic()
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGINT)
            try:
                code = proc.wait(timeout=EXIT_WITHIN_S)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                pytest.fail(f"run {n}: no exit within {EXIT_WITHIN_S} s of Ctrl-C at {delays[n]:.2f} s")
            outcomes.append((n, out, log, code, time.monotonic() - sent))
    for n, out, log, code, _ in outcomes:
        err = log.read_text()
        # 130, or killed by SIGINT (what a shell reports as 130: Python exits so when a KeyboardInterrupt
        # went through one of its own C-level evaluations, e.g. an extension's import, before being handled)
        assert code in (0, 130, -signal.SIGINT), f"run {n} (Ctrl-C at {delays[n]:.2f} s): exit {code}\n{err}"
        assert "Traceback" not in err and "error:" not in err, f"run {n} (Ctrl-C at {delays[n]:.2f} s):\n{err}"
        folder = out / "ctrlc"
        store = StudyStore(out, "ctrlc")
        kept = sum(store.verified_case_meta(i) is not None for i in range(CASES)) if folder.exists() else 0
        assert main(["run", str(path), "--out", str(out), "-q", "--workers", "1", "--no-report"]) == 0
        resumed = pd.read_parquet(folder / "cases.parquet")
        assert int(resumed["cached"].sum()) == kept  # every case finished before Ctrl-C was kept and reused
        pd.testing.assert_frame_equal(_manifest(folder), reference_manifest, check_exact=True)
        tables = _tables(folder)
        assert list(tables) == list(reference_tables)
        for name, table in tables.items():
            assert table.equals(reference_tables[name], check_metadata=True), f"run {n}: {name} differs"
        assert list(out.rglob(f"*{TMP_MARK}*")) == []
    codes = [code for *_, code, _ in outcomes]
    assert any(code != 0 for code in codes), "no Ctrl-C landed while the run was going"


def test_ctrl_c_at_a_few_moments_exits_130_and_a_resume_equals_a_clean_run(write_study, tmp_path):
    _interrupt_and_resume(write_study(STUDY), tmp_path, moments=4, seed=12)


@pytest.mark.slow
def test_ctrl_c_at_20_moments_exits_130_and_a_resume_equals_a_clean_run(write_study, tmp_path):
    _interrupt_and_resume(write_study(STUDY), tmp_path, moments=20, seed=20)
