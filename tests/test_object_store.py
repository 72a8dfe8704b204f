"""`cjoint run --out s3://...`: results written into an object store (a moto S3 server started here).

What is shown: the case files in the bucket are byte for byte those of a local run, the
manifest, units.json and provenance are there (the provenance says store mode ``url`` and
where), a second run reuses every case, a damaged object is found by its digest and run
again, the lock object keeps two runs apart and is broken only when stale, the plots and
reports go to a local copy, and URL-like --out values that are not supported are refused
before anything is written. The moto server runs in this process on 127.0.0.1 and a random
port; the S3 client finds it through AWS_ENDPOINT_URL, as a user's would find MinIO or Ceph.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import threading
import time
import uuid
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from runner.cli import main
from runner.execution import VOLATILE_COLUMNS
from runner.locations import OutLocationError, out_location
from runner.object_store import UrlStudyStore
from runner.store import StudyStore

ROOT = Path(__file__).resolve().parent.parent
STUDY = """\
name: s3sweep
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.05
  torque: {law: polynomial, a: 1.0, y: 0.5}
initial: {theta: 1.0}
simulation: {t_end: 2, dt: 0.02}
sweep:
  parameters:
    model.torque.y: [0.5, 1.0, 2.0]
"""
CASES = [0, 1, 2]


def batch_bytes(store: StudyStore) -> list[bytes]:
    """The study's batch files' bytes in the order of their names (the names' tokens are random; the
    first case in each name is not)."""
    return [store.read_file_bytes(p.rsplit("/", 1)[-1] if isinstance(p, str) else p.name) for p in store.data_files()]


def assert_same_cases(a: StudyStore, b: StudyStore) -> None:
    """The same cases with the same columns, units and digests (whatever the batch boundaries)."""
    assert a.stored_cases() == b.stored_cases() == CASES
    for case in CASES:
        assert a.case_table(case, verify=True).equals(b.case_table(case, verify=True)), case
        assert a.case_meta(case)["digest"] == b.case_meta(case)["digest"]
AWS_ENV = {"AWS_ACCESS_KEY_ID": "testing", "AWS_SECRET_ACCESS_KEY": "testing", "AWS_DEFAULT_REGION": "us-east-1"}


@pytest.fixture(scope="module")
def s3_server():
    """A moto S3 server on 127.0.0.1 (random port) and the environment that points S3 clients at it."""
    pytest.importorskip("moto.server", reason="moto[server] is not installed (pip install 'moto[server]')")
    pytest.importorskip("s3fs", reason="s3fs is not installed (pip install s3fs)")
    from moto.server import ThreadedMotoServer

    server = ThreadedMotoServer(ip_address="127.0.0.1", port=0, verbose=False)
    server.start()
    host, port = server.get_host_and_port()
    yield {**AWS_ENV, "AWS_ENDPOINT_URL": f"http://{host}:{port}"}
    server.stop()


@pytest.fixture
def s3(s3_server, monkeypatch, request):
    """A fresh bucket; this process's S3 clients pointed at the server. Returns (s3fs filesystem, bucket)."""
    import s3fs

    for name in ("AWS_PROFILE", "AWS_SESSION_TOKEN", "AWS_ENDPOINT_URL_S3"):
        monkeypatch.delenv(name, raising=False)
    for name, value in s3_server.items():
        monkeypatch.setenv(name, value)
    monkeypatch.setenv("AWS_CONFIG_FILE", os.devnull)
    monkeypatch.setenv("AWS_SHARED_CREDENTIALS_FILE", os.devnull)
    s3fs.S3FileSystem.clear_instance_cache()  # an instance made before these variables would not see them
    fs = s3fs.S3FileSystem(use_listings_cache=False)
    bucket = f"b-{uuid.uuid4().hex[:20]}"
    fs.mkdir(bucket)
    yield fs, bucket
    s3fs.S3FileSystem.clear_instance_cache()


def run(*args: str) -> int:
    """`cjoint run` in this process; one worker, so the cases run here too (no worker process to configure)."""
    return main(["run", *args, "-q", "--workers", "1"])


def manifest(data: bytes) -> pd.DataFrame:
    return pq.read_table(pa.BufferReader(data)).to_pandas().drop(columns=list(VOLATILE_COLUMNS))


def test_an_s3_run_stores_what_a_local_run_does_and_resumes_from_the_bucket(s3, write_study, tmp_path, capsys):
    fs, bucket = s3
    study = write_study(STUDY)
    assert run(str(study), "--out", str(tmp_path / "local"), "--no-report") == 0
    assert run(str(study), "--out", f"s3://{bucket}/runs/a", "--report-dir", str(tmp_path / "copy")) == 0
    printed = capsys.readouterr().out
    assert f"-> s3://{bucket}/runs/a/s3sweep [ok]" in printed
    local, remote = tmp_path / "local" / "s3sweep", f"{bucket}/runs/a/s3sweep"
    on_s3, here = UrlStudyStore(f"s3://{bucket}/runs/a", "s3sweep"), StudyStore(local.parent, local.name)
    assert len(fs.ls(f"{remote}/cases", detail=False)) == len(here.data_files())  # one object per batch
    assert batch_bytes(on_s3) == batch_bytes(here)  # the Parquet bytes themselves (same batches), not only the values
    assert_same_cases(on_s3, here)
    pd.testing.assert_frame_equal(manifest(fs.cat_file(f"{remote}/cases.parquet")),
                                  manifest((local / "cases.parquet").read_bytes()))
    assert json.loads(fs.cat_file(f"{remote}/units.json")) == json.loads((local / "units.json").read_text())
    prov = json.loads(fs.cat_file(f"{remote}/provenance.json"))
    assert prov["store"]["mode"] == "url" and prov["store"]["location"] == f"s3://{remote}"
    assert json.loads((local / "provenance.json").read_text())["store"] == {
        "mode": "shared", "location": str(local.resolve()), "why": f"local worker processes write into {local}"}
    assert not fs.exists(f"{remote}/.cjoint.lock")  # released
    assert not list(Path.cwd().glob("s3:*")), "a URL must never become a local folder"
    copy = tmp_path / "copy" / "s3sweep"  # the local copy: the same files, and the plots and reports
    assert batch_bytes(StudyStore(copy.parent, copy.name)) == batch_bytes(here)
    assert (copy / "plots" / "free_vibration.png").stat().st_size > 0
    assert (copy / "report.html").is_file() and (tmp_path / "copy" / "index.html").is_file()
    assert not fs.exists(f"{remote}/plots") and not fs.exists(f"{remote}/report.html")

    assert run(str(study), "--out", f"s3://{bucket}/runs/a", "--no-report") == 0
    assert "3/3 cases ok, 0 failed, 3 reused" in capsys.readouterr().out
    assert pq.read_table(pa.BufferReader(fs.cat_file(f"{remote}/cases.parquet"))).column("cached").to_pylist() \
        == [True, True, True]


def test_a_damaged_object_is_found_by_its_digest_and_run_again(s3, write_study, tmp_path, capsys):
    fs, bucket = s3
    study = write_study(STUDY)
    out, remote = f"s3://{bucket}/p", f"{bucket}/p/s3sweep"
    assert run(str(study), "--out", out, "--no-report") == 0
    store = UrlStudyStore(out, "s3sweep")
    file = f"{remote}/cases/{store.copy_of(1).file}"
    good = store.case_table(1)
    table = pq.read_table(pa.BufferReader(fs.cat_file(file)))
    theta = table.column("theta").to_numpy().copy()
    theta[10] += 1e-9  # one value changed; footer, key and recorded digest intact: only the digest can tell
    damaged = table.set_column(table.schema.get_field_index("theta"), table.schema.field("theta"), pa.array(theta))
    sink = pa.BufferOutputStream()
    pq.write_table(damaged.replace_schema_metadata(table.schema.metadata), sink, compression="zstd")
    fs.pipe_file(file, sink.getvalue().to_pybytes())
    capsys.readouterr()
    assert run(str(study), "--out", out, "--no-report") == 0
    assert "3/3 cases ok, 0 failed, 2 reused" in capsys.readouterr().out
    cached = pq.read_table(pa.BufferReader(fs.cat_file(f"{remote}/cases.parquet"))).column("cached").to_pylist()
    assert cached == [True, False, True]
    again = UrlStudyStore(out, "s3sweep")
    assert again.case_table(1, verify=True).equals(good) and not fs.exists(file)  # the damaged object is gone


# -- the lock object ---------------------------------------------------------------------------
def lock_for(fs, path: str, **kw):
    from runner.object_store import ObjectLock

    return ObjectLock(fs, path, **{"poll_s": 0.05, "settle_s": 0.0, **kw})


def test_a_held_lock_keeps_a_second_run_waiting_until_it_is_released(s3):
    fs, bucket = s3
    path = f"{bucket}/study/.cjoint.lock"
    first = lock_for(fs, path).acquire()
    said: list[str] = []
    with pytest.raises(TimeoutError):
        lock_for(fs, path).acquire(on_wait=said.append, timeout=0.3)
    assert len(said) == 1 and f"pid {os.getpid()} on {socket.gethostname()}" in said[0]
    first.release()
    assert not fs.exists(path)
    second = lock_for(fs, path).acquire(timeout=1)
    assert json.loads(fs.cat_file(path))["owner"] == second.token
    second.release()


def test_the_conditional_create_lets_exactly_one_of_simultaneous_runs_hold_the_lock(s3):
    fs, bucket = s3
    path = f"{bucket}/race/.cjoint.lock"
    locks = [lock_for(fs, path) for _ in range(8)]
    start, won = threading.Barrier(len(locks)), []

    def attempt(lock):
        start.wait()
        if lock._create():
            won.append(lock)

    threads = [threading.Thread(target=attempt, args=(lock,)) for lock in locks]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(won) == 1 and json.loads(fs.cat_file(path))["owner"] == won[0].token
    late = lock_for(fs, path)  # the create is conditional: an existing lock object is never overwritten
    assert not late._create() and json.loads(fs.cat_file(path))["owner"] == won[0].token


def test_a_stale_lock_is_broken_a_live_one_never(s3):
    fs, bucket = s3
    path = f"{bucket}/stale/.cjoint.lock"
    old = {"owner": "x", "pid": 1, "host": "elsewhere", "heartbeat": time.time() - 3600, "heartbeat_utc": "long ago"}
    fs.pipe_file(path, json.dumps(old).encode())
    said: list[str] = []
    lock = lock_for(fs, path).acquire(on_wait=said.append, timeout=2)
    assert "removing a stale lock" in said[0]
    lock.release()
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()  # a pid of this host that is gone: its lock is stale at once, whatever its heartbeat
    fs.pipe_file(path, json.dumps({**old, "pid": dead.pid, "host": socket.gethostname(),
                                   "heartbeat": time.time()}).encode())
    lock_for(fs, path).acquire(timeout=2).release()
    fresh = {**old, "heartbeat": time.time()}  # another host, a recent heartbeat: alive
    fs.pipe_file(path, json.dumps(fresh).encode())
    with pytest.raises(TimeoutError):
        lock_for(fs, path).acquire(timeout=0.3)
    assert json.loads(fs.cat_file(path)) == fresh


def test_the_holder_keeps_its_heartbeat_and_notices_a_takeover(s3, capsys):
    fs, bucket = s3
    path = f"{bucket}/beat/.cjoint.lock"
    lock = lock_for(fs, path, heartbeat_s=0.5).acquire()
    first = json.loads(fs.cat_file(path))["heartbeat"]
    assert until(lambda: json.loads(fs.cat_file(path))["heartbeat"] > first)  # a beat has just been written
    other = {"owner": "other", "pid": 1, "host": "elsewhere", "heartbeat": time.time()}
    fs.pipe_file(path, json.dumps(other).encode())  # another run takes it over, well before the next beat
    assert until(lambda: lock.lost)
    assert json.loads(fs.cat_file(path)) == other  # not overwritten by our heartbeat
    lock.release()
    assert json.loads(fs.cat_file(path)) == other  # not removed: it is not ours
    assert "was taken over by another run" in capsys.readouterr().err


def until(condition, timeout: float = 10.0) -> bool:
    """Whether ``condition()`` becomes true within ``timeout`` seconds (polled; the machine may be busy)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.02)
    return False


# -- what --out accepts ------------------------------------------------------------------------
@pytest.mark.parametrize("out, message", [
    ("ftp://host/x", "looks like a URL but is not one"),
    ("s3:bucket/x", "looks like a URL but is not one"),
    ("s3://", "name a bucket"),
    ("s3://bucket/../x", "'..' are not allowed"),
])
def test_unsupported_url_like_outs_are_refused_with_exit_2(out, message, write_study, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    study = write_study(STUDY)
    with pytest.raises(SystemExit) as exit_:
        main(["run", str(study), "--out", out, "-q"])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["study.yaml"]  # nothing written, no "s3:" folder


def test_a_missing_filesystem_package_is_named(monkeypatch):
    import runner.locations as locations

    monkeypatch.setattr(locations, "find_spec", lambda name: None)
    with pytest.raises(OutLocationError, match=r"needs the Python package 's3fs': pip install s3fs"):
        out_location("s3://bucket/x")
    with pytest.raises(OutLocationError, match=r"package 'gcsfs': pip install gcsfs"):
        out_location("gs://bucket/x")
    assert out_location("file:///tmp/x") == Path("/tmp/x")  # a local folder, with the local store's guarantees
    assert out_location("C:results") == Path("C:results")  # a drive letter is no protocol


def test_a_missing_package_stops_the_command_with_exit_2(write_study, tmp_path, capsys):
    try:  # gcsfs is not a dependency of the tests: its absence is the case shown
        import gcsfs  # noqa: F401
        pytest.skip("gcsfs is installed here: the missing-package path is shown by the test above")
    except ImportError:
        pass
    with pytest.raises(SystemExit) as exit_:
        main(["run", str(write_study(STUDY)), "--out", "gs://bucket/x", "-q"])
    assert exit_.value.code == 2 and "pip install gcsfs" in capsys.readouterr().err


def test_a_memory_store_holds_the_local_bytes_and_refuses_worker_processes(write_study, tmp_path, capsys):
    fsspec = pytest.importorskip("fsspec", reason="fsspec is not installed (it comes with s3fs)")

    study = write_study(STUDY)
    assert run(str(study), "--out", str(tmp_path / "local"), "--no-report") == 0
    assert run(str(study), "--out", f"memory://{tmp_path.name}", "--no-report") == 0
    fs = fsspec.filesystem("memory")
    assert batch_bytes(UrlStudyStore(f"memory://{tmp_path.name}", "s3sweep")) == \
        batch_bytes(StudyStore(tmp_path / "local", "s3sweep"))
    capsys.readouterr()
    assert main(["run", str(study), "--out", "memory://m", "-q", "--workers", "2"]) == 2
    assert "lives in this process only" in capsys.readouterr().err


# -- worker processes and Dask writing into the bucket themselves --------------------------------
def cli(env: dict[str, str], *args: str, cwd: Path) -> subprocess.CompletedProcess:
    """`cjoint run` in a process of its own, so that its worker processes start with the S3 variables."""
    env = {**{k: v for k, v in os.environ.items() if not k.startswith(("CJOINT_", "AWS_"))}, **env,
           "PYTHONPATH": str(ROOT), "AWS_CONFIG_FILE": os.devnull, "AWS_SHARED_CREDENTIALS_FILE": os.devnull}
    return subprocess.run([sys.executable, "-m", "runner.cli", "run", *args, "-q", "--no-report"], env=env, cwd=cwd,
                          capture_output=True, text=True, timeout=600)


@pytest.mark.slow
@pytest.mark.parametrize("executor", ["local", "dask"])
def test_worker_processes_write_into_the_bucket_directly(executor, s3, s3_server, write_study, tmp_path):
    if executor == "dask":
        pytest.importorskip("distributed", reason="the dask extra is not installed")
    fs, bucket = s3
    study = write_study(STUDY)
    assert cli(s3_server, str(study), "--out", str(tmp_path / "local"), "--workers", "1", cwd=tmp_path).returncode == 0
    done = cli(s3_server, str(study), "--out", f"s3://{bucket}/w", "--executor", executor, "--workers", "2",
               cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    remote = f"{bucket}/w/s3sweep"
    assert_same_cases(UrlStudyStore(f"s3://{bucket}/w", "s3sweep"), StudyStore(tmp_path / "local", "s3sweep"))
    store = json.loads(fs.cat_file(f"{remote}/provenance.json"))["store"]
    assert store["mode"] == "url"
    if executor == "dask":
        assert f"dask: store mode url (all 2 workers write to s3://{bucket}/w)" in done.stdout
    resumed = cli(s3_server, str(study), "--out", f"s3://{bucket}/w", "--executor", executor, "--workers", "2",
                  cwd=tmp_path)
    assert resumed.returncode == 0 and "3 reused" in resumed.stdout


@pytest.mark.slow
def test_dask_workers_that_cannot_reach_the_bucket_return_their_files_to_the_client(s3, write_study, monkeypatch,
                                                                                       capsys):
    """auto probes the URL as it does a folder: a worker whose S3 endpoint is another (here: a closed
    port) cannot read the client's token object, so the client writes the returned files into the bucket."""
    pytest.importorskip("distributed", reason="the dask extra is not installed")
    from dask.distributed import LocalCluster

    from runner.execution.dask_cluster import run_dask
    from runner.run import build_tasks
    from runner.study.load import load_study_text

    fs, bucket = s3
    good = os.environ["AWS_ENDPOINT_URL"]
    closed = socket.socket()
    closed.bind(("127.0.0.1", 0))  # bound, never listening: connections are refused at once
    monkeypatch.setenv("AWS_ENDPOINT_URL", f"http://127.0.0.1:{closed.getsockname()[1]}")
    monkeypatch.setenv("AWS_MAX_ATTEMPTS", "1")
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        monkeypatch.setenv("AWS_ENDPOINT_URL", good)  # the client's; the spawned worker keeps the other
        study = load_study_text(STUDY)
        url = f"s3://{bucket}/ret"
        tasks, _, _ = build_tasks(study, url, None)
        modes: list[tuple[str, str]] = []
        records = list(run_dask([[t] for t in tasks], 1, cluster.scheduler_address, "auto",
                                lambda mode, why: modes.append((mode, why))))
    closed.close()
    assert modes == [("return", f"1 of 1 workers do not see {url}")]
    assert [r.status for r in sorted(records, key=lambda r: r.case)] == ["ok", "ok", "ok"]
    assert len(fs.ls(f"{bucket}/ret/s3sweep/cases", detail=False)) == 3  # a one-case batch per task, one PUT each
    assert UrlStudyStore(url, "s3sweep").stored_cases() == CASES


def test_without_conditional_creates_the_lock_is_created_then_verified(s3):
    """The fallback for stores the runner does not trust with conditional creates (gs://, az://)."""
    fs, bucket = s3
    path = f"{bucket}/verify/.cjoint.lock"
    first = lock_for(fs, path, conditional=False, settle_s=0.05).acquire(timeout=1)
    with pytest.raises(TimeoutError):
        lock_for(fs, path, conditional=False).acquire(timeout=0.3)
    assert json.loads(fs.cat_file(path))["owner"] == first.token
    first.release()
    assert not fs.exists(path)


def test_cjoint_run_from_python_takes_a_url_and_draws_plots_and_reports_in_the_local_copy(write_study, tmp_path):
    import cjoint

    fsspec = pytest.importorskip("fsspec", reason="fsspec is not installed (it comes with s3fs)")

    summary = cjoint.run(write_study(STUDY), out=f"memory://py-{tmp_path.name}", workers=1, progress=False,
                         report_dir=tmp_path / "copy")
    assert summary.ok == 3 and summary.folder == f"memory://py-{tmp_path.name}/s3sweep"
    assert summary.local_copy == tmp_path / "copy" / "s3sweep"
    assert (summary.local_copy / "report.html").is_file() and summary.plots
    assert all(Path(p).is_relative_to(summary.local_copy) for p in summary.plots)
    frame = cjoint.load(summary.local_copy)  # the copy is an ordinary study folder
    assert frame.attrs["provenance"]["store"]["location"] == summary.folder
    fs = fsspec.filesystem("memory")
    assert fs.cat_file(f"/py-{tmp_path.name}/s3sweep/cases.parquet") == \
        (summary.local_copy / "cases.parquet").read_bytes()
    with pytest.raises(OutLocationError, match="not one this runner writes to"):
        cjoint.run(write_study(STUDY), out="ftp://x/y", progress=False)
