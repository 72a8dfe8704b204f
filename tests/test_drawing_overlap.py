"""A run draws each study (figures, report, verdicts) in a drawer process while the next study computes.

Real CLI runs, real worker and drawer processes, real Parquet. The drawing of a study is held
open by the test hook ``CJOINT_DRAW_FAULT=hold:<study>:<file>`` (it waits until <file> exists and
writes <file>.waiting with its pid when it starts waiting), so what happens meanwhile is
observed without timing anything: the next study's results appear while the drawing waits, the
folder stays locked, a second run waits for it, Ctrl-C stops it.
"""

from __future__ import annotations

import fcntl
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from runner.cli import main
from runner.drawing import DRAW_FAULT_ENV
from runner.files import LOCK_NAME, TMP_MARK
from runner.freshness import STAMP_NAME
from runner.paths import ROOT
from runner.store import StudyStore
from run_support import assert_same_results, group_alive, launch_run, wait_until, write_studies

THESIS = [ROOT / "studies" / "thesis" / f"{name}.yaml" for name in ("fig2_5_torque_fit_N3_F20", "table4_2_torque_fit")]


def _stamps(study: Path) -> dict:
    path = study / STAMP_NAME
    return json.loads(path.read_text()) if path.exists() else {}


def test_a_study_is_drawn_in_another_process_while_the_next_one_computes(tmp_path, monkeypatch):
    folder, out = write_studies(tmp_path, "a", "b"), tmp_path / "res"
    # a's drawing may end only once b's manifest is written: a run that draws a before computing b would wait
    # out the hook's limit and then draw a before b exists (the order checked below)
    monkeypatch.setenv(DRAW_FAULT_ENV, f"hold:a:{out / 'b' / 'cases.parquet'}")
    assert main(["run", str(folder), "--out", str(out), "-q", "--workers", "2"]) == 0
    waiting = Path(f"{out / 'b' / 'cases.parquet'}.waiting")
    assert int(waiting.read_text()) != os.getpid()  # drawn in a drawer process, not in the run's own
    figure = out / "a" / "plots" / "free_vibration.png"
    assert figure.stat().st_mtime_ns >= (out / "b" / "cases.parquet").stat().st_mtime_ns
    assert "plots" in _stamps(out / "a") and "verdicts" in _stamps(out / "a")
    assert (out / "a" / "report.html").is_file() and (out / "index.html").is_file()


def test_the_folder_stays_locked_until_its_drawing_is_written_and_a_second_run_waits_then_reuses(tmp_path):
    folder, out = write_studies(tmp_path, "a", "b"), tmp_path / "res"
    release = tmp_path / "release"
    first = launch_run([str(folder), "--out", str(out), "-q", "--workers", "2", "--no-report"],
                    {DRAW_FAULT_ENV: f"hold:a:{release}"}, tmp_path / "first.err")
    wait_until(lambda: Path(f"{release}.waiting").exists(), "a's drawing to start")
    assert len(pd.read_parquet(out / "a" / "cases.parquet")) == 4  # computed; its figures not yet drawn
    assert not (out / "a" / "plots" / "free_vibration.png").exists()
    with open(out / "a" / LOCK_NAME, "a+") as handle:
        with pytest.raises(BlockingIOError):  # still held by the first run
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    second = launch_run([str(folder / "a.yaml"), "--out", str(out), "-q", "--workers", "2", "--no-report"], {},
                     tmp_path / "second.err")
    wait_until(lambda: "waiting for it to finish" in (tmp_path / "second.err").read_text(), "the second run to wait")
    release.write_text("")
    first_out, _ = first.communicate(timeout=120)
    second_out, _ = second.communicate(timeout=120)
    assert first.returncode == 0 and second.returncode == 0, (tmp_path / "second.err").read_text()
    assert (out / "a" / "plots" / "free_vibration.png").is_file()
    assert "a: 4/4 cases ok, 0 failed, 4 reused" in second_out  # it waited for the drawing, then reused


def test_a_failing_drawing_is_written_down_and_the_next_study_completes(tmp_path, monkeypatch):
    folder, out = write_studies(tmp_path, "a", "b"), tmp_path / "res"
    monkeypatch.setenv(DRAW_FAULT_ENV, "fail:a")
    assert main(["run", str(folder), "--out", str(out), "-q", "--workers", "2"]) == 0  # a figure is not a case
    error = json.loads((out / "a" / "plot_error.json").read_text())["error"]
    assert "injected plot failure" in error
    assert pd.read_parquet(out / "a" / "cases.parquet")["status"].tolist() == ["ok"] * 4  # the results stay
    assert StudyStore(out, "a").stored_cases() == [0, 1, 2, 3]
    assert "plots" not in _stamps(out / "a")  # nothing drawn, nothing stamped
    assert "plots failed" in (out / "a" / "report.html").read_text()
    assert (out / "b" / "plots" / "free_vibration.png").is_file() and not (out / "b" / "plot_error.json").exists()
    monkeypatch.delenv(DRAW_FAULT_ENV)
    assert main(["run", str(folder), "--out", str(out), "-q", "--workers", "2"]) == 0
    assert not (out / "a" / "plot_error.json").exists() and (out / "a" / "plots" / "free_vibration.png").is_file()


def test_a_drawer_that_dies_is_replaced_and_its_study_written_down_as_not_drawn(tmp_path, monkeypatch):
    folder, out = write_studies(tmp_path, "a", "b", "c"), tmp_path / "res"
    monkeypatch.setenv(DRAW_FAULT_ENV, "abort:b")
    assert main(["run", str(folder), "--out", str(out), "-q", "--workers", "2", "--no-report"]) == 0
    assert "drawing process died" in json.loads((out / "b" / "plot_error.json").read_text())["error"]
    assert pd.read_parquet(out / "b" / "cases.parquet")["status"].tolist() == ["ok"] * 4
    for name in ("a", "c"):  # drawn before the crash, or by the pool that replaced the broken one
        assert (out / name / "plots" / "free_vibration.png").is_file()
        assert not (out / name / "plot_error.json").exists()
    assert not list(out.rglob(f"*{TMP_MARK}*"))


def test_ctrl_c_during_a_drawing_exits_130_at_once_and_leaves_nothing_half_written(tmp_path):
    folder, out = write_studies(tmp_path, "a", "b"), tmp_path / "res"
    never = tmp_path / "never"
    proc = launch_run([str(folder), "--out", str(out), "-q", "--workers", "2"], {DRAW_FAULT_ENV: f"hold:a:{never}"},
                   tmp_path / "run.err")
    wait_until(lambda: Path(f"{never}.waiting").exists() and (out / "b" / "provenance.json").exists(),
           "a's drawing to hold and b to be computed")
    time.sleep(0.5)  # b is being drawn or done; a's drawing holds
    os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole group
    sent = time.monotonic()
    proc.communicate(timeout=30)
    err = (tmp_path / "run.err").read_text()
    assert proc.returncode == 130, err
    assert time.monotonic() - sent < 10
    assert "Traceback" not in err
    wait_until(lambda: not group_alive(proc.pid), "the run's processes to end", timeout=10)
    assert pd.read_parquet(out / "a" / "cases.parquet")["status"].tolist() == ["ok"] * 4
    assert (out / "a" / "provenance.json").is_file()
    assert not list(out.rglob(f"*{TMP_MARK}*"))
    assert "plots" not in _stamps(out / "a") and not (out / "a" / "plot_error.json").exists()
    # the next run reuses every case and draws what the interrupted one did not
    done = subprocess.run([sys.executable, "-m", "runner.cli", "run", str(folder), "--out", str(out), "-q",
                           "--workers", "2"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "a: 4/4 cases ok, 0 failed, 4 reused" in done.stdout
    assert (out / "a" / "plots" / "free_vibration.png").is_file() and "plots" in _stamps(out / "a")


def test_the_overlapped_run_gives_the_results_of_studies_run_one_at_a_time(tmp_path):
    together, alone = tmp_path / "together", tmp_path / "alone"
    assert main(["run", *map(str, THESIS), "--out", str(together), "-q", "--workers", "2"]) == 0
    for study in THESIS:  # one study per run: drawn in the run's own process, after its computing
        assert main(["run", str(study), "--out", str(alone), "-q", "--workers", "2"]) == 0
    assert_same_results(together, alone, [study.stem for study in THESIS])
    for study in THESIS:
        a, b = together / study.stem, alone / study.stem
        assert sorted(p.name for p in (a / "plots").iterdir()) == sorted(p.name for p in (b / "plots").iterdir())


def test_update_baseline_without_reports_is_refused(tmp_path, capsys):
    folder, out = write_studies(tmp_path, "a"), tmp_path / "res"
    assert main(["run", str(folder), "--out", str(out), "--update-baseline", "--no-report",
                 "--baseline", str(tmp_path / "baseline")]) == 2
    err = capsys.readouterr().err
    assert "--no-report" in err and "verdicts.json" in err and "Traceback" not in err
    assert not out.exists() and not (tmp_path / "baseline").exists()

