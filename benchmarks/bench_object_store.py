"""Benchmark: results in an object store (a moto S3 server on 127.0.0.1) against a local folder.

Small free-vibration cases (fixed-step RK4, 101 rows per file: the cost of storing a file is
large against computing it, the worst case for a remote store), run in this process
(``execute`` with the local executor and one worker, so the client and the cases share one
process and no worker needs the S3 variables). Timed, in alternating rounds:

- ``run``: the cases computed and written: into a local folder, and into ``s3://``;
- ``resume``: the reuse check of every stored case (footers, then each batch object holding a
  candidate read and its cases' digests checked): ``UrlStudyStore`` fetching 64 objects
  concurrently, against the same check fetching them one after the other (``StudyStore._read_tables``,
  the local store's loop);
- ``units``: units.json's footer reads: concurrent ranged GETs against one ``open`` per file.

The server is moto in a process of its own on this machine (its CPU taken from the same two
cores), not a real S3 10-50 ms of network away: the concurrent reads gain more against a
real store's latency than shown here, and the s3 / local run ratio says little about one.

Run: python benchmarks/bench_object_store.py [--cases N] [--rounds R]  (needs moto[server] and s3fs)
"""

from __future__ import annotations

import argparse
import copy
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import uuid
from pathlib import Path

from _common import machine, ratio

STUDY = """\
name: bench_object_store
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.05
  torque: {law: polynomial, a: 1.0, y: 0.5}
initial: {theta: 1.0}
simulation: {t_end: 10, dt: 0.1, method: rk4, step: 0.01}
sweep:
  parameters:
    model.torque.y: {start: 0.0, stop: 2.0, num: CASES}
"""


def start_server() -> subprocess.Popen:
    """moto's S3 server in a process of its own (in this one it would compete for the GIL)."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    server = subprocess.Popen([sys.executable, "-m", "moto.server", "-H", "127.0.0.1", "-p", str(port)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.environ.update(AWS_ENDPOINT_URL=f"http://127.0.0.1:{port}", AWS_ACCESS_KEY_ID="bench",
                      AWS_SECRET_ACCESS_KEY="bench", AWS_DEFAULT_REGION="us-east-1")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            return server
        except OSError:
            time.sleep(0.2)
    server.kill()
    raise RuntimeError("the moto server did not start")


def timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=500)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    import s3fs

    from runner.execution import RunOptions, execute
    from runner.run import build_tasks
    from runner.store import StudyStore, open_store
    from runner.study.load import load_study

    print(machine())
    server = start_server()
    fs = s3fs.S3FileSystem()
    times: dict[str, list[float]] = {k: [] for k in ("local", "s3", "resume batched", "resume one by one",
                                                      "units batched", "units one by one")}
    opts = RunOptions(executor="local", workers=1, force=True, progress=False)
    try:
        with tempfile.TemporaryDirectory(prefix="cjoint-bench-") as tmp:
            path = Path(tmp) / "study.yaml"
            path.write_text(STUDY.replace("CASES", str(args.cases)))
            study = load_study(path)
            for r in range(args.rounds):
                bucket = f"bench-{uuid.uuid4().hex[:12]}"
                fs.mkdir(bucket)
                roots = {"local": Path(tmp) / f"r{r}", "s3": f"s3://{bucket}/r"}
                for name in (("local", "s3") if r % 2 == 0 else ("s3", "local")):
                    store = open_store(roots[name], study.name)
                    store.prepare()
                    tasks, _, _ = build_tasks(study, store.root, None)
                    times[name].append(timed(lambda: execute(tasks, store, opts)))
                store = open_store(roots["s3"], study.name)
                keys = {t.index: t.key for t in tasks}
                serial = copy.copy(store)  # the same store, its objects fetched one after the other
                serial._read_tables = lambda paths: StudyStore._read_tables(serial, paths)
                pairs = [("resume batched", lambda: store.verified_metas(keys)),
                         ("resume one by one", lambda: serial.verified_metas(keys)),
                         ("units batched", lambda: store._read_schemas(store.data_files())),
                         ("units one by one", lambda: [store._read_schema(p) for p in store.data_files()])]
                for name, fn in (pairs if r % 2 == 0 else pairs[::-1]):
                    times[name].append(timed(fn))
                assert len(store.verified_metas(keys)) == args.cases
                shutil.rmtree(roots["local"], ignore_errors=True)
                print(f"  round {r + 1}: " + ", ".join(f"{k} {v[-1]:.2f} s" for k, v in times.items())
                      + f"; load average {os.getloadavg()[0]:.2f}")
    finally:
        server.terminate()
        server.wait()

    def paired(a: str, b: str, tag: str) -> str:
        per_round = [x / y for x, y in zip(times[a], times[b])]
        ratio(f"object_store.{tag}:min", min(times[a]) / min(times[b]))  # of the best times
        ratio(f"object_store.{tag}:median", statistics.median(per_round))  # of the paired rounds
        return (f"{a} / {b}: median of the rounds {statistics.median(per_round):.2f} (min {min(per_round):.2f}, "
                f"max {max(per_round):.2f}); best {min(times[a]):.2f} s against {min(times[b]):.2f} s")

    print(f"{args.cases} cases, {args.rounds} rounds, moto server on 127.0.0.1:")
    print("  run:    " + paired("s3", "local", "run_s3_vs_local"))
    print("  resume: " + paired("resume batched", "resume one by one", "resume_batched_vs_one_by_one"))
    print("  units:  " + paired("units batched", "units one by one", "units_batched_vs_one_by_one"))
    print(f"load average at the end {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
