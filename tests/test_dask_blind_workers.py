"""Dask workers that cannot see the client's results folder (issue: clusters without a shared file system).

A real `dask scheduler` and `dask worker` processes, the workers in mount namespaces where
the client's folder is hidden under an empty tmpfs and no C compiler is on PATH
(``dask_cluster_support``). The client is this process, through ``cjoint run``. A run
probes that the workers are blind, returns the case files through Dask, and stores
exactly the files a local run stores; the FMU backend runs the client's FMU on workers
that never built one; a worker whose packages differ is refused before any case runs;
a worker killed mid-run does not lose the run.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from runner.cli import main
from runner.store import StudyStore

pytest.importorskip("dask.distributed")

from dask_cluster_support import start_cluster, worker_fmu  # noqa: E402

FREE = """\
name: blind_free
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.05
  torque: {law: polynomial, a: 1.0, y: 0.5}
initial: {theta: 1.0}
simulation: {t_end: 10, dt: 0.02, method: rk4, step: 0.01}
sweep:
  parameters:
    model.torque.y: {start: 0.0, stop: 2.0, num: 8}
"""

FREQUENCY = """\
name: blind_frequency
kind: frequency_sweep
model: {inertia: 1.0, damping: 0.1, torque: {law: polynomial, a: 1.0, y: 0.5}}
forcing: {amplitude: 0.15}
frequencies: {start: 0.9, stop: 1.5, num: 3}
integration: {steps_per_period: 24, settle_periods: 40, initial_settle_periods: 60, settle_tol: 0.001,
              measure_periods: 2}
sweep:
  parameters:
    model.damping: [0.05, 0.4, 0.1, 0.2]
"""

FMU = """\
name: blind_fmu
kind: free_vibration
model:
  inertia: 748.199e-6
  damping: 22e-3
  torque: {law: polynomial, a: 1.3734157, y: 1.9261543}
initial: {theta: 0.1}
simulation: {t_end: 0.3, dt: 0.001}
sweep:
  parameters:
    initial.theta: [0.05, 0.1, 0.2]
"""

VOLATILE = ["wall_time_s", "cached"]


@pytest.fixture(scope="module")
def blind(tmp_path_factory):
    """Scheduler and two blind workers, shared by this module's tests (not by the kill test)."""
    base = tmp_path_factory.mktemp("blind")
    cluster = start_cluster(base, base / "client", workers=2)
    yield cluster
    cluster.close()


def run_both(write_study, text: str, cluster, tmp_path, *extra: str, capsys=None) -> tuple[Path, Path, str]:
    """The study through the blind workers (results in the hidden folder) and locally in this process:
    (dask results, local results, what the dask run printed)."""
    path = write_study(text, "study.yaml")
    dask_out, local_out = cluster.hidden / f"res-{tmp_path.name}", tmp_path / "local"
    assert main(["run", str(path), "--out", str(dask_out), "-q", "--no-report", "--executor", "dask",
                 "--scheduler", cluster.address, "--workers", "2", *extra]) == 0
    printed = capsys.readouterr().out if capsys else ""
    assert main(["run", str(path), "--out", str(local_out), "-q", "--no-report", "--workers", "1", *extra]) == 0
    return dask_out, local_out, printed


def assert_same_results(dask_out: Path, local_out: Path, study: str, cases: int) -> None:
    """Every case in the client's folder, its columns, units and digest the local run's (the batch
    boundaries may differ: other workers, other chunks); the manifests equal."""
    a, b = StudyStore(dask_out, study), StudyStore(local_out, study)
    assert a.stored_cases() == b.stored_cases() == list(range(cases))
    for case in range(cases):
        assert a.case_table(case, verify=True).equals(b.case_table(case, verify=True)), case
        assert a.case_meta(case)["digest"] == b.case_meta(case)["digest"]
    ma = pd.read_parquet(dask_out / study / "cases.parquet").drop(columns=VOLATILE)
    mb = pd.read_parquet(local_out / study / "cases.parquet").drop(columns=VOLATILE)
    assert (ma["status"] == "ok").all()
    pd.testing.assert_frame_equal(ma, mb)


def test_blind_workers_return_a_free_vibration_sweep_to_the_client(blind, write_study, tmp_path, capsys):
    dask_out, local_out, printed = run_both(write_study, FREE, blind, tmp_path, capsys=capsys)
    assert "store mode return (2 of 2 workers do not see" in printed  # probed, not assumed
    assert_same_results(dask_out, local_out, "blind_free", 8)
    assert not list(dask_out.glob(".cjoint-probe-*"))  # the probe token is removed
    before = {p.name: p.stat().st_mtime_ns for p in (dask_out / "blind_free" / "cases").iterdir()}
    assert main(["run", str(tmp_path / "study.yaml"), "--out", str(dask_out), "-q", "--no-report",
                 "--executor", "dask", "--scheduler", blind.address]) == 0  # resume: nothing left to run
    assert pd.read_parquet(dask_out / "blind_free" / "cases.parquet")["cached"].all()
    assert {p.name: p.stat().st_mtime_ns for p in (dask_out / "blind_free" / "cases").iterdir()} == before


def test_asking_for_shared_mode_on_blind_workers_stores_nothing_on_the_client(blind, write_study, tmp_path):
    # the counter-check of the probe: told the folder is shared, the workers write into their own
    # tmpfs, and the client's folder holds no case file at all
    path = write_study(FREE, "study.yaml")
    out = blind.hidden / f"res-{tmp_path.name}"
    assert main(["run", str(path), "--out", str(out), "-q", "--no-report", "--executor", "dask",
                 "--scheduler", blind.address, "--store-mode", "shared"]) == 1
    assert (pd.read_parquet(out / "blind_free" / "cases.parquet")["status"] == "failed").all()
    assert not list((out / "blind_free" / "cases").glob("*.parquet"))


@pytest.mark.slow
def test_blind_workers_run_a_frequency_sweep(blind, write_study, tmp_path):
    dask_out, local_out, _ = run_both(write_study, FREQUENCY, blind, tmp_path)
    assert_same_results(dask_out, local_out, "blind_frequency", 4)


@pytest.mark.slow
def test_blind_workers_run_the_client_fmu_they_never_built(blind, write_study, tmp_path, monkeypatch):
    from dask.distributed import Client

    monkeypatch.setenv("CJOINT_FMU_CACHE", str(blind.hidden / "client-fmu-cache"))  # hidden from the workers
    dask_out, local_out, _ = run_both(write_study, FMU, blind, tmp_path, "--backend", "fmu")
    assert_same_results(dask_out, local_out, "blind_fmu", 3)

    from runner.backends.fmu import checksum, resolve_fmu

    client_sha = checksum(resolve_fmu("c"))
    with Client(blind.address) as client:
        seen = client.run(worker_fmu)
    assert len(seen) == 2
    for sha, folder in seen.values():
        assert sha == client_sha  # the client's bytes, not a build of the worker's own
        assert "/uploaded/" in folder and not folder.startswith(str(blind.hidden / "client-fmu-cache"))
    import json

    assert json.loads((dask_out / "blind_fmu" / "provenance.json").read_text())["fmu_sha256"] == {"fmu": client_sha}


FAKE_VERSION = '''\
"""Dask --preload: this worker reports another numpy version than the client's."""
import runner.provenance as provenance

_real = provenance.versions
provenance.versions = lambda: {**_real(), "numpy": "0.0.0+other"}
'''


def test_a_worker_with_other_package_versions_is_refused_before_any_case(tmp_path, write_study, capsys):
    from dask.distributed import Client

    (tmp_path / "preload").mkdir()
    preload = tmp_path / "preload" / "cjoint_fake_numpy.py"
    preload.write_text(FAKE_VERSION)
    cluster = start_cluster(tmp_path, tmp_path / "client", workers=1, preload=preload)
    try:
        out = cluster.hidden / "res"
        code = main(["run", str(write_study(FREE, "study.yaml")), "--out", str(out), "-q", "--no-report",
                     "--executor", "dask", "--scheduler", cluster.address])
        err = capsys.readouterr().err
        assert code == 1
        assert "WorkerEnvironmentError" in err and "package numpy 0.0.0+other (client " in err
        assert not list(out.glob("*/cases/*.parquet"))
        with Client(cluster.address) as client:
            assert list(client.run(lambda dask_worker: dask_worker.state.executed_count).values()) == [0]
    finally:
        cluster.close()


KILL = FREE.replace("t_end: 10,", "t_end: 150,").replace("num: 8", "num: 24").replace("name: blind_free",
                                                                                    "name: blind_kill")


@pytest.mark.slow
def test_kill_9_of_a_blind_worker_mid_run_still_completes(tmp_path, write_study):
    cluster = start_cluster(tmp_path, tmp_path / "client", workers=2)
    try:
        path = write_study(KILL, "study.yaml")
        out = cluster.hidden / "res"
        env = {k: v for k, v in os.environ.items() if k != "CJOINT_FAULT_INJECT"}
        proc = subprocess.Popen([sys.executable, "-m", "runner.cli", "run", str(path), "--out", str(out), "-q",
                                 "--no-report", "--executor", "dask", "--scheduler", cluster.address, "--workers", "2"],
                                env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        cases = out / "blind_kill" / "cases"
        deadline = time.monotonic() + 300
        def stored() -> int:  # cases in the whole batch files the client has written
            return len(StudyStore(out, "blind_kill").stored_cases()) if cases.is_dir() else 0

        while time.monotonic() < deadline and stored() < 2 and proc.poll() is None:
            time.sleep(0.05)
        cluster.kill(cluster.workers[0])
        done_at_kill = stored()
        output, _ = proc.communicate(timeout=600)
        assert proc.returncode == 0, output
        assert 2 <= done_at_kill < 24, "the kill must land part-way through the sweep"
        assert main(["run", str(path), "--out", str(tmp_path / "local"), "-q", "--no-report", "--workers", "1"]) == 0
        assert_same_results(out, tmp_path / "local", "blind_kill", 24)
    finally:
        cluster.close()
