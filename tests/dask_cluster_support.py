"""A real `dask scheduler` and `dask worker` processes for the tests, the workers blind to a folder.

Each worker starts in a mount namespace of its own (``unshare -m``) with a fresh tmpfs
mounted over the folder that holds the client's results (and the client's FMU cache), so
the worker cannot see what the client wrote there, as on a cluster without a shared file
system. The workers' PATH is the virtual environment's bin folder only: there is no C
compiler, so a worker cannot build the FMU itself either. Their FMU cache is inside the
tmpfs, empty at start.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
UNSHARE, MOUNT, SH = shutil.which("unshare"), shutil.which("mount"), shutil.which("sh")
#: inside the namespace: mount the tmpfs over $0, then become the worker
HIDE_AND_EXEC = 'mount -t tmpfs tmpfs "$0" && exec "$@"'


def hiding_supported(folder: Path) -> str | None:
    """None when this machine lets us hide ``folder`` from a process, else why not."""
    if not (UNSHARE and MOUNT and SH):
        return "unshare, mount or sh is not installed"
    folder.mkdir(parents=True, exist_ok=True)
    (folder / ".hidden-probe").write_text("the client's")
    probe = subprocess.run([UNSHARE, "-m", "--propagation", "private", SH, "-c", HIDE_AND_EXEC, str(folder),
                            SH, "-c", 'test ! -e "$0/.hidden-probe"', str(folder)],
                           capture_output=True, text=True, timeout=30, env={"PATH": os.path.dirname(MOUNT)})
    (folder / ".hidden-probe").unlink()
    return None if probe.returncode == 0 else f"unshare -m with a tmpfs is not permitted here: {probe.stderr.strip()}"


@dataclass
class Cluster:
    """A scheduler (visible to all) and workers, each in a namespace where ``hidden`` is an empty tmpfs."""

    base: Path
    hidden: Path
    procs: list[subprocess.Popen] = field(default_factory=list)
    workers: list[subprocess.Popen] = field(default_factory=list)
    address: str = ""

    def start_scheduler(self) -> None:
        info = self.base / "scheduler.json"
        self.procs.append(subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
             "--no-dashboard", "--scheduler-file", str(info)], env=self._env(), cwd=self.base,
            stdout=subprocess.DEVNULL, stderr=open(self.base / "scheduler.log", "w")))
        deadline = time.monotonic() + 120
        while not info.exists() and time.monotonic() < deadline:
            self._alive()
            time.sleep(0.1)
        self.address = json.loads(info.read_text())["address"]

    def start_worker(self, preload: Path | None = None) -> subprocess.Popen:
        """A single-threaded worker without a nanny (kill -9 kills the worker itself); a
        ``preload`` module (dask's --preload) runs in the worker before it connects."""
        n = len(self.workers)
        extra = ["--preload", preload.stem] if preload else []
        env = self._env(PATH=str(Path(sys.executable).parent), CJOINT_FMU_CACHE=str(self.hidden / "worker-fmu-cache"),
                        NUMBA_NUM_THREADS="1", **({"PYTHONPATH": f"{ROOT}{os.pathsep}{preload.parent}"} if preload else {}))
        proc = subprocess.Popen(
            [UNSHARE, "-m", "--propagation", "private", SH, "-c", HIDE_AND_EXEC.replace("mount ", f"{MOUNT} "),
             str(self.hidden), sys.executable, "-m", "distributed.cli.dask_worker", self.address, "--nthreads", "1",
             "--no-nanny", "--no-dashboard", "--memory-limit", "0", "--name", f"blind-{n}", *extra],
            env=env, cwd=self.base, stdout=subprocess.DEVNULL, stderr=open(self.base / f"worker-{n}.log", "w"))
        self.procs.append(proc)
        self.workers.append(proc)
        return proc

    def wait_for_workers(self, n: int) -> None:
        from dask.distributed import Client

        with Client(self.address, timeout=60) as client:
            client.wait_for_workers(n, timeout=180)

    def kill(self, proc: subprocess.Popen) -> None:
        proc.send_signal(signal.SIGKILL)
        proc.wait()

    def close(self) -> None:
        for proc in reversed(self.procs):
            if proc.poll() is None:
                proc.terminate()
        for proc in self.procs:
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()

    def _alive(self) -> None:
        for proc in self.procs:
            if proc.poll() is not None:
                logs = "\n".join(p.read_text()[-2000:] for p in self.base.glob("*.log"))
                raise RuntimeError(f"a cluster process exited ({proc.args[:4]}, rc {proc.returncode}):\n{logs}")

    def _env(self, **extra: str) -> dict[str, str]:
        env = {k: v for k, v in os.environ.items() if not k.startswith(("CJOINT_", "DASK_"))}
        env.update(PYTHONPATH=str(ROOT), DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED="False")
        env.update(extra)
        return env


def start_cluster(base: Path, hidden: Path, workers: int, preload: Path | None = None) -> Cluster:
    """Scheduler and ``workers`` blind workers; skips the test when hiding is not permitted."""
    why = hiding_supported(hidden)
    if why:
        pytest.skip(why)
    cluster = Cluster(base, hidden)
    try:
        cluster.start_scheduler()
        for _ in range(workers):
            cluster.start_worker(preload)
        cluster.wait_for_workers(workers)
    except BaseException:
        cluster.close()
        raise
    return cluster


def worker_fmu() -> tuple[str, str]:
    """On a worker (sent by value, as the workers do not import the tests): the SHA-256 of the
    FMU its ``fmu`` backend runs, and the folder it takes it from."""
    from runner.backends.fmu import checksum, resolve_fmu

    path = resolve_fmu("c")
    return checksum(path), str(path.parent)


def _send_by_value() -> None:
    import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])


_send_by_value()
