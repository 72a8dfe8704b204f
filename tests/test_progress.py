"""Progress off a terminal: a line when a study starts, one every interval while it runs, one when it ends.

The captured run is a real `cjoint run` of a folder of two studies with stdout to a pipe (not a
terminal), the interval set small through $CJOINT_PROGRESS_INTERVAL; the second study runs far
longer than the interval, so it must print periodic lines between its start and its end.
"""

from __future__ import annotations

import io
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from runner import progress as pg

STUDY = """\
name: {name}
kind: free_vibration
title: "{name}"
source: tests
model:
  inertia: 1.0
  damping: 0.5
  torque: {{law: polynomial, a: 1.0, y: 0.0}}
initial: {{theta: 0.1}}
simulation: {{t_end: {t_end}, dt: {dt}}}
"""

ROOT = Path(__file__).resolve().parent.parent


def test_a_captured_run_of_a_folder_prints_study_k_of_n_and_periodic_lines(tmp_path):
    folder = tmp_path / "studies"
    folder.mkdir()
    (folder / "a_short.yaml").write_text(STUDY.format(name="short", t_end=1, dt=0.1))
    (folder / "b_long.yaml").write_text(STUDY.format(name="long", t_end=600, dt=0.001))  # ~1 s or more of RK
    env = {**os.environ, pg.INTERVAL_ENV: "0.05", "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-m", "runner.cli", "run", str(folder), "--out", str(tmp_path / "out"),
                           "--workers", "1", "--no-report"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    starts = [i for i, line in enumerate(lines) if line.endswith(("started, 1 cases; ETA unknown until a case finishes",))
              or " started, 1 cases; " in line]
    assert [lines[i].split("]")[0] for i in starts] == ["[study 1/2", "[study 2/2"]
    end_short = next(i for i, line in enumerate(lines) if line.startswith("[study 1/2] short: 1/1 cases ok"))
    end_long = next(i for i, line in enumerate(lines) if line.startswith("[study 2/2] long: 1/1 cases ok"))
    assert starts[0] < end_short < starts[1] < end_long
    periodic = [line for line in lines[starts[1] + 1:end_long]
                if re.fullmatch(r"\[study 2/2\] long: [01]/1 cases done, \d+ s so far; ETA .*", line)]
    assert periodic, done.stdout  # the long study is not silent off a terminal
    assert "ETA" in lines[end_short] and "for the run" in lines[end_short]  # the run's ETA after study 1


def test_the_eta_is_the_mean_case_time_times_the_cases_left(monkeypatch):
    clock = [100.0]
    monkeypatch.setattr(pg.time, "monotonic", lambda: clock[0])
    run = pg.begin_run([2, 3])
    assert run.eta_s() is None and "unknown" in run.eta_text()
    with pg.study_progress("a", 2, enabled=False) as advance:
        clock[0] += 4.0
        advance(object())  # a case run: 4 s
        advance(type("Reused", (), {"cached": True})())  # reused: done, but not a measure of cost
    assert (run.study, run.done, run.ran) == (1, 2, 1)
    assert run.eta_s() == pytest.approx(4.0 / 1 * 3)
    assert pg.finished_line("a: ok").startswith("[study 1/2] a: ok; ETA 12 s for the run")


def test_lines_off_a_terminal_every_interval(monkeypatch):
    monkeypatch.setenv(pg.INTERVAL_ENV, "0.02")
    pg.begin_run([1])
    out = io.StringIO()  # not a terminal
    with pg.study_progress("slow", 1, enabled=True, stream=out) as advance:
        time.sleep(0.3)
        advance(object())
    lines = out.getvalue().splitlines()
    assert lines[0] == "[study 1/1] slow: started, 1 cases; ETA unknown until a case finishes"
    assert sum(bool(re.fullmatch(r"\[study 1/1\] slow: 0/1 cases done, 0 s so far; ETA unknown until a case "
                                 r"finishes", line)) for line in lines) >= 3


def test_a_bad_interval_is_refused(monkeypatch):
    monkeypatch.setenv(pg.INTERVAL_ENV, "soon")
    with pytest.raises(ValueError, match="CJOINT_PROGRESS_INTERVAL"):
        pg.interval()
    monkeypatch.setenv(pg.INTERVAL_ENV, "0")
    with pytest.raises(ValueError, match="> 0"):
        pg.interval()
