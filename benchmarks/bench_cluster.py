"""Benchmark: Dask store modes, case files returned to the client against written by the workers.

2,000 small free-vibration cases (fixed-step RK4, 1,000 steps, 101 rows per file: small, so
the cost of moving a file is large against the cost of computing it, the worst case for
return mode) on the runner's own LocalCluster of 2 workers, already started and warmed up.
Timed: ``runner.execution.execute`` with ``store_mode`` "shared" (each worker writes its
files into the results folder) and "return" (each worker sends a chunk's files as bytes to
the client, which writes them), in alternating rounds on the same cluster. The figure is
the median over rounds of each round's ratio return / shared (the two runs are seconds
apart; the machine's speed drifts), with the ratio of the best times beside it, and the same
for the CPU seconds of the client and the workers together (less sensitive to other tenants
of the machine than wall time). The load average is printed per run: on a shared machine
the client, which writes every file in return mode, competes with the workers for the cores.

Run: python benchmarks/bench_cluster.py [--cases N] [--rounds R]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from _common import machine, ratio

STUDY = """\
name: bench_cluster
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

MODES = ("shared", "return")


def warm_worker() -> None:
    from fmu_src.model import compiled
    from runner.kinds import load_kinds

    load_kinds()
    compiled.warm_up(1)


def run_once(mode: str, study, out: Path, address: str) -> tuple[float, int, int, float]:
    """One execute() of the study into ``out`` in store mode ``mode``: wall time, cases ok, bytes stored,
    CPU seconds of the client and the workers together."""
    from dask.distributed import Client

    from runner.execution import RunOptions, execute
    from runner.run import build_tasks
    from runner.store import StudyStore

    tasks, _, _ = build_tasks(study, out, None)
    store = StudyStore(out, study.name)
    store.prepare()
    opts = RunOptions(executor="dask", scheduler=address, workers=2, force=True, progress=False, store_mode=mode)
    with Client(address) as client:
        before, cpu0 = client.run(time.process_time), time.process_time()
        start = time.perf_counter()
        outcome = execute(tasks, store, opts)
        wall = time.perf_counter() - start
        after, cpu1 = client.run(time.process_time), time.process_time()
    cpu = cpu1 - cpu0 + sum(after[w] - before[w] for w in after)
    size = sum(p.stat().st_size for p in (store.dir / "cases").glob("*.parquet"))
    return wall, outcome.ok, size, cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=2000)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    from dask.distributed import Client

    from runner.execution import start_local_cluster
    from runner.study.load import load_study

    print(machine())
    with tempfile.TemporaryDirectory(prefix="cjoint-bench-") as tmp:
        root = Path(tmp)
        path = root / "bench_cluster.yaml"
        path.write_text(STUDY.replace("CASES", str(args.cases)))
        study = load_study(path)
        cluster = start_local_cluster(2)
        try:
            with Client(cluster) as client:
                client.run(warm_worker)
            walls: dict[str, list[float]] = {m: [] for m in MODES}
            cpus: dict[str, list[float]] = {m: [] for m in MODES}
            for r in range(args.rounds):
                for mode in MODES if r % 2 == 0 else MODES[::-1]:  # alternate which mode goes first
                    out = root / f"results-{r}-{mode}"
                    wall, ok, size, cpu = run_once(mode, study, out, cluster.scheduler_address)
                    shutil.rmtree(out, ignore_errors=True)
                    assert ok == args.cases, f"{args.cases - ok} cases failed"
                    walls[mode].append(wall)
                    cpus[mode].append(cpu)
                    print(f"  round {r + 1}, {mode:6s}: {wall:7.2f} s ({args.cases / wall:5.0f} cases/s, "
                          f"{size / args.cases / 1e3:.1f} kB per file), CPU of client + workers {cpu:6.2f} s; "
                          f"load average {os.getloadavg()[0]:.2f}")
        finally:
            cluster.close()
    paired = [ret / sh for ret, sh in zip(walls["return"], walls["shared"])]
    print(f"dask LocalCluster, 2 workers, {args.cases} cases, {args.rounds} rounds: return / shared, median of the "
          f"rounds {statistics.median(paired):.2f} (min {min(paired):.2f}, max {max(paired):.2f}); best times "
          f"shared {min(walls['shared']):.2f} s, return {min(walls['return']):.2f} s, "
          f"{min(walls['return']) / min(walls['shared']):.2f} (target <= 1.3); medians shared "
          f"{statistics.median(walls['shared']):.2f} s, return {statistics.median(walls['return']):.2f} s")
    ratio("cluster.return_vs_shared:min", min(walls["return"]) / min(walls["shared"]), "<=1.3")  # best times
    ratio("cluster.return_vs_shared:median", statistics.median(paired), "<=1.3")  # of the paired rounds
    cpu_paired = [ret / sh for ret, sh in zip(cpus["return"], cpus["shared"])]
    print(f"CPU seconds of client + workers, return / shared: median of the rounds {statistics.median(cpu_paired):.2f} "
          f"(min {min(cpu_paired):.2f}, max {max(cpu_paired):.2f}); per case shared "
          f"{1e3 * min(cpus['shared']) / args.cases:.2f} ms, return {1e3 * min(cpus['return']) / args.cases:.2f} ms "
          f"(best rounds); load average at the end {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
