"""Benchmark (b): a 2,000-case sweep through the runner's executor on a Dask LocalCluster, 1 vs 2 workers.

The sweep is a free-vibration study with fixed-step RK4 (10,000 steps per case, so the
batched native path runs the compiled kernels), each case written to its own Parquet file
as in a real run. Timed: ``runner.execution.execute`` with executor dask on an already started
LocalCluster (the runner's own, ``runner.execution.start_local_cluster``) whose workers have
imported the code and loaded the kernels (cluster start and warm-up are printed apart). Rounds
alternate 1 and 2 workers. The machine's speed drifts by 10 % and more within a minute (other
tenants of the host), so the figure is the median over rounds of each round's ratio (its two
runs are seconds apart), with the range of those ratios and the ratio of the best times beside it. The
workers' CPU time over the wall time says how many cores they actually got (on a shared
machine, 2 workers may not get 2 cores).

Run: python benchmarks/bench_dask.py [--cases N] [--rounds R]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from _common import machine, ratio, timed

STUDY = """\
name: bench_dask
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.05
  torque: {law: polynomial, a: 1.0, y: 0.5}
initial: {theta: 1.0}
simulation: {t_end: 50, dt: 0.05, method: rk4, step: 0.005}
sweep:
  parameters:
    model.torque.y: {start: 0.0, stop: 2.0, num: CASES}
"""


def warm_worker() -> int:
    """Import what a case needs and load the compiled kernels; returns the kernels' thread count."""
    from fmu_src.model import compiled
    from runner.kinds import load_kinds

    load_kinds()
    compiled.warm_up(1)
    return compiled.default_threads()


def run_once(workers: int, tasks, root: Path) -> tuple[float, float, int, float]:
    """One timed execute() of ``tasks`` (built for results folder ``root``) on a fresh LocalCluster:
    wall time, cluster start time, cases ok, CPU seconds the workers got meanwhile."""
    from dask.distributed import Client

    from runner.execution import RunOptions, execute, start_local_cluster
    from runner.store import StudyStore

    t_start, cluster = timed(lambda: start_local_cluster(workers))
    try:
        with Client(cluster) as client:
            threads = set(client.run(warm_worker).values())
            assert threads == {1}, f"kernels in dask workers must run serially, got {threads}"
            store = StudyStore(root, tasks[0].study)
            store.prepare()
            opts = RunOptions(executor="dask", scheduler=cluster.scheduler_address, workers=workers, force=True,
                              progress=False)
            before = client.run(time.process_time)
            wall, outcome = timed(lambda: execute(tasks, store, opts))
            after = client.run(time.process_time)
        ok = outcome.ok
        return wall, t_start, ok, sum(after[w] - before[w] for w in after)
    finally:
        cluster.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=2000)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    from runner.run import build_tasks
    from runner.study.load import load_study

    print(machine())
    with tempfile.TemporaryDirectory(prefix="cjoint-bench-") as tmp:
        root = Path(tmp)
        path = root / "bench_dask.yaml"
        path.write_text(STUDY.replace("CASES", str(args.cases)))
        study = load_study(path)
        tasks, _, _ = build_tasks(study, root / "results", None)
        print(f"problem: {len(tasks)} free-vibration cases, RK4 10,000 steps each, one Parquet file per case")
        walls: dict[int, list[float]] = {1: [], 2: []}
        cpu_per_case = {1: [], 2: []}
        for r in range(args.rounds):
            for workers in (1, 2):
                out = root / f"results-{r}-{workers}"
                tasks_w, _, _ = build_tasks(study, out, None)
                start = time.perf_counter()
                wall, t_cluster, ok, cpu = run_once(workers, tasks_w, out)
                shutil.rmtree(out, ignore_errors=True)
                assert ok == len(tasks), f"{len(tasks) - ok} cases failed"
                walls[workers].append(wall)
                cpu_per_case[workers].append(cpu / len(tasks))
                print(f"  round {r + 1}, {workers} worker(s): execute {wall:7.2f} s "
                      f"({len(tasks) / wall:6.0f} cases/s); workers busy {cpu / wall:.2f} cores on average; "
                      f"cluster start {t_cluster:.2f} s; "
                      f"total with start and warm-up {time.perf_counter() - start:.2f} s")
        best = {w: min(v) for w, v in walls.items()}
        paired = [one / two for one, two in zip(walls[1], walls[2])]  # each round's 1- and 2-worker runs
        print(f"dask LocalCluster, {len(tasks)} cases, {args.rounds} rounds: speed-up of 2 workers over 1, "
              f"median of the rounds {statistics.median(paired):.2f} x (range {min(paired):.2f}-{max(paired):.2f}); "
              f"best times {best[1]:.2f} s and {best[2]:.2f} s, {best[1] / best[2]:.2f} x (target >= 1.8 x)")
        ratio("dask.speedup_2_vs_1_workers:min", best[1] / best[2], ">=1.8")  # of the best times
        ratio("dask.speedup_2_vs_1_workers:median", statistics.median(paired), ">=1.8")  # of the paired rounds
        print("worker CPU time per case: " + ", ".join(
            f"{w} worker(s) {1e3 * min(v):.2f} ms" for w, v in cpu_per_case.items())
              + " (equal figures: the work divides over workers; a speed-up short of the worker count then "
                "means the workers did not get the cores)")


if __name__ == "__main__":
    main()
