"""Hostile and sloppy study files: every one is refused with exit 2, one short message naming
file:line (the file alone when it is empty or too big), no traceback, nothing written, and
bounded time and memory (issue #12).

The corpus (tests/hostile_corpus.py) is written into tmp_path by the tests. All files go
through ``cjoint validate`` and ``cjoint run`` in one child process under a memory limit
and a per-file alarm (one process keeps the start-up cost out of the 10 s per file); a
sample also goes through the real ``cjoint`` command line, one subprocess per file.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from hostile_corpus import CASES, GOOD, write_corpus
from runner.cli import main
from runner.study import StudyError, load_study_text
from runner.study.limits import Limits

ROOT = Path(__file__).resolve().parent.parent
MEMORY_LIMIT = 1 << 30  # address space of the child: 1 GiB
SECONDS_PER_FILE = 10
MAX_MESSAGE_LINES = 6

# The child: cjoint validate / run in-process on each file, an alarm per call, one JSON line per file.
BATCH = textwrap.dedent("""
    import contextlib, io, json, resource, signal, sys, time
    from pathlib import Path

    resource.setrlimit(resource.RLIMIT_AS, ({limit}, {limit}))
    from runner.cli import main

    class Timeout(Exception):
        pass

    def alarm(*_):
        raise Timeout()

    signal.signal(signal.SIGALRM, alarm)
    out_root = Path(sys.argv[1])
    with contextlib.redirect_stdout(io.StringIO()):
        main(["validate", {good!r}])  # warm up: imports, the unit registry, the schema
    for name in sys.argv[2:]:
        row = {{"file": name}}
        for cmd in ("validate", "run"):
            err = io.StringIO()
            argv = [cmd, name] + (["--out", str(out_root / Path(name).stem), "-q"] if cmd == "run" else [])
            start = time.perf_counter()
            signal.alarm({seconds})
            try:
                with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                    code = main(argv)
            except Timeout:
                code = "timeout"
            except BaseException as exc:
                code = "raised " + type(exc).__name__
            finally:
                signal.alarm(0)
            row[cmd] = {{"code": code, "err": err.getvalue(), "seconds": time.perf_counter() - start}}
        print(json.dumps(row), flush=True)
    print(json.dumps({{"maxrss_kb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}}))
""")


def _env() -> dict[str, str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    env.pop("CJOINT_DEBUG", None)
    return env


def _limit_memory() -> None:  # preexec_fn of the CLI subprocesses
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def _check_message(err: str, path: Path, line) -> list[str]:
    """What is wrong with one refusal's stderr (empty: it is as promised)."""
    wrong = []
    if "Traceback" in err:
        wrong.append("traceback")
    found = re.search(re.escape(str(path)) + r":(\d+): ", err)
    if line is False:
        if f"{path}: " not in err and not found:
            wrong.append("file not named")
    elif not found:
        wrong.append("no file:line")
    elif line is not None and int(found.group(1)) != line:
        wrong.append(f"line {found.group(1)}, expected {line}")
    lines = err.strip().splitlines()
    if not lines or len(lines) > MAX_MESSAGE_LINES or any(len(x) > 500 for x in lines):
        wrong.append(f"{len(lines)} lines, longest {max(map(len, lines), default=0)} characters")
    return wrong


def test_corpus_is_large_and_named_uniquely():
    names = [name for name, _, _ in CASES]
    assert len(names) >= 120
    assert len(set(names)) == len(names)


def test_every_hostile_file_is_refused_clearly_in_bounded_time_and_memory(tmp_path):
    files = write_corpus(tmp_path / "corpus")
    good = tmp_path / "good.yaml"
    good.write_text(GOOD)
    out = tmp_path / "out"
    script = BATCH.format(limit=MEMORY_LIMIT, seconds=SECONDS_PER_FILE, good=str(good))
    proc = subprocess.run([sys.executable, "-c", script, str(out), *(str(p) for p, _ in files.values())],
                          capture_output=True, text=True, env=_env(), timeout=len(files) * 2 * SECONDS_PER_FILE)
    assert proc.returncode == 0, proc.stderr[-2000:]
    rows = [json.loads(line) for line in proc.stdout.splitlines()]
    maxrss_kb = rows.pop()["maxrss_kb"]
    assert len(rows) == len(files)
    failures = {}
    by_path = {str(p): (name, line) for name, (p, line) in files.items()}
    for row in rows:
        name, line = by_path[row["file"]]
        wrong = []
        for cmd in ("validate", "run"):
            result = row[cmd]
            if result["code"] != 2:
                wrong.append(f"{cmd} exit {result['code']}")
            if result["seconds"] > SECONDS_PER_FILE:
                wrong.append(f"{cmd} took {result['seconds']:.1f} s")
            wrong += [f"{cmd}: {w}" for w in _check_message(result["err"], Path(row["file"]), line)]
        if wrong:
            failures[name] = (wrong, row["validate"]["err"][:300])
    assert not failures, "\n".join(f"{k}: {v}" for k, v in failures.items())
    assert maxrss_kb * 1024 < MEMORY_LIMIT
    assert not out.exists() or not any(out.rglob("*")), sorted(out.rglob("*"))[:5]


SAMPLE = ["latin1_notes_line10", "empty", "python_name", "billion_laughs_lists", "grid_1e9_ranges"]


def _cjoint() -> list[str]:
    cjoint = Path(sys.executable).with_name("cjoint")
    return [str(cjoint)] if cjoint.exists() else [sys.executable, "-m", "runner.cli"]


def test_a_sample_through_the_cjoint_command_line(tmp_path):
    """Each file in its own ``cjoint run``: its time beyond the start-up of ``cjoint validate`` on a good
    file (seconds on an idle machine, more on a loaded one) is under 10 s."""
    files = write_corpus(tmp_path / "corpus")
    good = tmp_path / "good.yaml"
    good.write_text(GOOD)
    start = time.perf_counter()
    subprocess.run([*_cjoint(), "validate", str(good)], check=True, capture_output=True, env=_env(), timeout=120)
    startup = time.perf_counter() - start
    for name in SAMPLE:
        path, line = files[name]
        out = tmp_path / "out" / name
        start = time.perf_counter()
        proc = subprocess.run([*_cjoint(), "run", str(path), "--out", str(out), "-q"], capture_output=True, text=True,
                              env=_env(), timeout=2 * startup + SECONDS_PER_FILE, preexec_fn=_limit_memory)
        assert time.perf_counter() - start - startup < SECONDS_PER_FILE, name
        assert proc.returncode == 2, (name, proc.stderr)
        assert not _check_message(proc.stderr, path, line), (name, proc.stderr)
        assert not out.exists(), name


# --- limits that can be raised, and the messages around them ------------------------------------

GRID = GOOD + "sweep:\n  parameters:\n    initial.theta: {start: 0, stop: 1, num: 12}\n" \
              "    initial.omega: {start: 0, stop: 1, num: 10}\n"


def test_case_cap_is_checked_before_expansion_and_can_be_raised(tmp_path, capsys):
    with pytest.raises(StudyError, match=r"120 cases \(grid of 12 x 10\)"):
        load_study_text(GRID, limits=Limits(max_cases=119))
    assert len(load_study_text(GRID, limits=Limits(max_cases=120)).cases) == 120
    path = tmp_path / "grid.yaml"
    path.write_text(GRID)
    assert main(["validate", str(path), "--max-cases", "100"]) == 2
    assert "--max-cases" in capsys.readouterr().err
    assert main(["validate", str(path), "--max-cases", "1000"]) == 0
    assert main(["validate", str(path)]) == 0  # the raised cap did not stick


def test_step_cap_names_the_count_and_can_be_raised(tmp_path, capsys):
    text = GOOD.replace("simulation: {t_end: 1, dt: 0.01}", "simulation: {t_end: 10, dt: 0.01, method: rk4, step: 1e-6}")
    path = tmp_path / "steps.yaml"
    path.write_text(text)
    assert main(["validate", str(path), "--max-steps", "1000000"]) == 2
    err = capsys.readouterr().err
    assert f"{path}:9: simulation: 1e+07 integration steps" in err, err
    assert main(["validate", str(path)]) == 0  # 1e7 steps is under the default 5e7


def test_set_errors_name_the_argument_not_the_file(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    assert main(["validate", str(path), "--set", "model.inertia=.inf"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: --set model.inertia") and f"{path}:" not in err, err
    assert main(["validate", str(path), "--set", "model.dampign=1"]) == 2
    err = capsys.readouterr().err
    assert "error: --set model.dampign" in err and "did you mean 'damping'" in err, err
    assert main(["validate", str(path), "--set", "notes=!!python/name:os.system"]) == 2
    err = capsys.readouterr().err
    assert "error: --set notes=" in err and "unsupported YAML tag" in err, err
    assert main(["validate", str(path), "--set", "model.inertia"]) == 2
    assert "expected key.path=value" in capsys.readouterr().err


def test_backend_names_come_from_the_backends_registry():
    from runner.backends import BACKENDS

    for name in ("native", "fmu", "fmu_py"):
        text = GOOD.replace("dt: 0.01}", f"dt: 0.01, backend: {name}}}")
        assert load_study_text(text).cases[0].simulation.backend == name
    with pytest.raises(StudyError) as info:
        load_study_text(GOOD.replace("dt: 0.01}", "dt: 0.01, backend: fmu_pi}"))
    message = str(info.value)
    assert "did you mean 'fmu_py'" in message and ", ".join(sorted(BACKENDS)) in message


def test_a_simulation_case_has_a_time_limit_by_default():
    from runner.study.limits import DEFAULT_TIME_LIMIT

    assert load_study_text(GOOD).cases[0].simulation.case_time_limit == DEFAULT_TIME_LIMIT
    limited = load_study_text(GOOD.replace("dt: 0.01}", "dt: 0.01, time_limit: 3}"))
    assert limited.cases[0].simulation.case_time_limit == 3


def test_valid_units_and_merge_keys_still_read():
    merged = GOOD.replace("initial: {theta: 0.01, omega: 0}", "initial: {<<: {theta: 0.02}, omega: 0}")
    assert load_study_text(merged).cases[0].initial.theta == pytest.approx(0.02)
    study = load_study_text(GOOD.replace("748.199 kg*mm^2", "7.48199e-4 kg*m**2"))
    assert study.cases[0].model.inertia == pytest.approx(7.48199e-4)


def test_schema_into_a_closed_pipe_prints_no_broken_pipe_error():
    proc = subprocess.run(f"{' '.join(_cjoint())} schema | head -c 10", shell=True, capture_output=True, text=True,
                          env=_env(), timeout=60)
    assert proc.stdout == '{\n  "$defs"'[:10]
    assert "BrokenPipe" not in proc.stderr and "Traceback" not in proc.stderr and "Exception" not in proc.stderr, \
        proc.stderr
